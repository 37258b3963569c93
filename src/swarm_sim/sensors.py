"""Foot-bot sensors, vectorised with numpy: the 24-ray proximity ring and the range-and-bearing sensor.

Both work on plain arrays (robot poses, payload outline in the world frame), so they are testable against
hand-computed geometry and cost well under a millisecond per tick for tens of robots.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from swarm_core import footbot

ANGLES = np.asarray(footbot.PROXIMITY_ANGLES)


def readings_from_distances(d: np.ndarray) -> np.ndarray:
    """ARGoS foot-bot proximity model: 1.0 if d < 0.009889556 m, else 0.0100527 / (d + 0.000163144); 0 for no hit."""
    d = np.asarray(d, dtype=float)
    out = np.where(d < 0.009889556, 1.0, 0.0100527 / (np.where(np.isfinite(d), d, 1.0) + 0.000163144))
    return np.where(np.isfinite(d), out, 0.0)


def _ray_circles(origins, dirs, centres, radius, max_range):
    """Distance along each ray (k rays) to the nearest of m circles; inf if none within max_range."""
    if len(centres) == 0:
        return np.full(len(origins), np.inf)
    oc = origins[:, None, :] - centres[None, :, :]             # k x m x 2
    b = np.einsum("kmi,ki->km", oc, dirs)
    c = np.einsum("kmi,kmi->km", oc, oc) - radius * radius
    disc = b * b - c
    t = -b - np.sqrt(np.maximum(disc, 0.0))
    t = np.where(c <= 0, 0.0, t)                               # ray starts inside a circle: touching
    ok = (disc >= 0) & (t >= 0) & (t <= max_range)
    return np.where(ok, t, np.inf).min(axis=1)


def _ray_segments(origins, dirs, a, b, max_range):
    """Distance along each ray (k rays) to the nearest of e segments a->b; inf if none within max_range."""
    e = b - a                                                   # e x 2
    denom = dirs[:, None, 0] * e[None, :, 1] - dirs[:, None, 1] * e[None, :, 0]   # k x e
    w = a[None, :, :] - origins[:, None, :]                     # k x e x 2
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[..., 0] * e[None, :, 1] - w[..., 1] * e[None, :, 0]) / denom
        s = (w[..., 0] * dirs[:, None, 1] - w[..., 1] * dirs[:, None, 0]) / denom
    ok = (np.abs(denom) > 1e-15) & (t >= 0) & (t <= max_range) & (s >= 0) & (s <= 1)
    return np.where(ok, t, np.inf).min(axis=1)


def proximity(poses: np.ndarray, outline_world: np.ndarray, payload_polygon_world, near_payload: np.ndarray,
              max_range: float = footbot.PROXIMITY_RANGE, radius: float = footbot.RADIUS) -> np.ndarray:
    """Distances (n x 24) from each robot's rim to the first obstacle along each ray; inf when nothing is hit.

    ``outline_world``: payload vertices (k x 2) in the world frame; ``near_payload``: which robots are close enough
    to the payload for their rays to reach it (the others skip the ray-edge test).
    """
    n = len(poses)
    out = np.full((n, len(ANGLES)), np.inf)
    if n == 0:
        return out
    xy = poses[:, :2]
    a_edges = outline_world
    b_edges = np.roll(outline_world, -1, axis=0)
    reach = 2 * radius + max_range
    diff = xy[:, None, :] - xy[None, :, :]
    dist2 = np.einsum("ijk,ijk->ij", diff, diff)
    for i in range(n):
        ang = poses[i, 2] + ANGLES
        dirs = np.c_[np.cos(ang), np.sin(ang)]
        origins = xy[i] + radius * dirs
        near = np.flatnonzero((dist2[i] < reach * reach))
        near = near[near != i]
        d = _ray_circles(origins, dirs, xy[near], radius, max_range)
        if near_payload[i]:
            dp = _ray_segments(origins, dirs, a_edges, b_edges, max_range)
            inside = shapely.contains_xy(payload_polygon_world, origins[:, 0], origins[:, 1])
            dp = np.where(inside, 0.0, dp)
            d = np.minimum(d, dp)
        out[i] = d
    return out


@dataclass
class RabSample:
    """What one receiver hears of one emitter in one tick."""
    sender: str
    range: float
    bearing: float
    data: bytes


def wrap(a):
    return (np.asarray(a) + math.pi) % (2 * math.pi) - math.pi


def range_and_bearing(names, poses, alive, data, beacon_xy, rng: np.random.Generator, rab_range: float,
                      range_noise: float = 0.0, bearing_noise: float = 0.0, drop: float = 0.0,
                      occluder=None, beacon_name: str = "payload") -> list[list[RabSample]]:
    """Per receiver: readings of every live emitter within ``rab_range`` and of the CoM beacon.

    Bearings are in the receiver's frame, counter-clockwise from its front, wrapped to [-pi, pi]. ``occluder``: a
    shapely geometry (the payload, world frame) that blocks robot-to-robot lines of sight when given. Noise and drops
    draw from ``rng`` in a fixed order, so the same seed gives the same readings.
    """
    n = len(poses)
    xy = poses[:, :2]
    diff = xy[None, :, :] - xy[:, None, :]                     # [i, j] = j - i
    rng_ij = np.hypot(diff[..., 0], diff[..., 1])
    bear_ij = wrap(np.arctan2(diff[..., 1], diff[..., 0]) - poses[:, 2:3])
    heard = (rng_ij <= rab_range) & ~np.eye(n, dtype=bool) & np.asarray(alive)[None, :]
    if occluder is not None and n > 1:
        ii, jj = np.nonzero(np.triu(heard | heard.T, 1))
        if len(ii):
            lines = shapely.linestrings(np.stack([xy[ii], xy[jj]], axis=1))
            blocked = shapely.crosses(lines, occluder) | shapely.within(lines, occluder)
            heard[ii[blocked], jj[blocked]] = False
            heard[jj[blocked], ii[blocked]] = False
    bdiff = np.asarray(beacon_xy)[None, :] - xy
    b_rng = np.hypot(bdiff[:, 0], bdiff[:, 1])
    b_bear = wrap(np.arctan2(bdiff[:, 1], bdiff[:, 0]) - poses[:, 2])
    noisy = range_noise > 0 or bearing_noise > 0
    out: list[list[RabSample]] = []
    for i in range(n):
        row = []
        js = np.flatnonzero(heard[i])
        r = rng_ij[i, js]
        b = bear_ij[i, js]
        rb, bb = b_rng[i:i + 1], b_bear[i:i + 1]
        if noisy:
            r = np.maximum(0.0, r + rng.normal(0.0, range_noise, len(js)) if range_noise > 0 else r)
            b = wrap(b + rng.normal(0.0, bearing_noise, len(js))) if bearing_noise > 0 else b
            rb = np.maximum(0.0, rb + rng.normal(0.0, range_noise, 1)) if range_noise > 0 else rb
            bb = wrap(bb + rng.normal(0.0, bearing_noise, 1)) if bearing_noise > 0 else bb
        keep = rng.random(len(js)) >= drop if drop > 0 else np.ones(len(js), bool)
        for j, rr, be, k in zip(js, r, b, keep):
            if k:
                row.append(RabSample(names[j], float(rr), float(be), data[j]))
        if b_rng[i] <= rab_range:
            row.append(RabSample(beacon_name, float(rb[0]), float(bb[0]), b""))
        out.append(row)
    return out
