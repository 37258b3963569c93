"""Foot-bot sensors, vectorised with numpy: the 24-ray proximity ring and the range-and-bearing sensor.

Both work on plain arrays (robot poses, payload outline in the world frame), so they are testable against
hand-computed geometry and cost well under a millisecond per tick for tens of robots.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import shapely

from swarm_core import footbot

ANGLES = np.asarray(footbot.PROXIMITY_ANGLES)


def readings_from_distances(d: np.ndarray) -> np.ndarray:
    """ARGoS foot-bot proximity model: 1.0 if d < 0.009889556 m, else 0.0100527 / (d + 0.000163144); 0 for no hit."""
    d = np.asarray(d, dtype=float)
    out = np.where(d < 0.009889556, 1.0, 0.0100527 / (np.where(np.isfinite(d), d, 1.0) + 0.000163144))
    return np.where(np.isfinite(d), out, 0.0)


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
    k = len(ANGLES)
    if n == 0:
        return np.full((0, k), np.inf)
    xy = poses[:, :2]
    ang = poses[:, 2:3] + ANGLES                                # n x 24, all rays of all robots at once
    dirs = np.stack([np.cos(ang), np.sin(ang)], axis=-1)        # n x 24 x 2
    origins = xy[:, None, :] + radius * dirs
    # rays against the other robots' discs: only pairs within reach (rim to rim <= max_range)
    reach = 2 * radius + max_range
    diff = xy[:, None, :] - xy[None, :, :]
    near = np.einsum("ijk,ijk->ij", diff, diff) < reach * reach
    np.fill_diagonal(near, False)
    out = np.full((n, k), np.inf)
    ii, jj = np.nonzero(near)                                   # the pairs within reach only
    if len(ii):
        oc = origins[ii] - xy[jj][:, None, :]                   # p x 24 x 2
        b = np.einsum("pki,pki->pk", oc, dirs[ii])
        c = np.einsum("pki,pki->pk", oc, oc) - radius * radius
        disc = b * b - c
        t = -b - np.sqrt(np.maximum(disc, 0.0))
        t = np.where(c <= 0, 0.0, t)                            # ray starts inside a disc: touching
        np.minimum.at(out, ii, np.where((disc >= 0) & (t >= 0) & (t <= max_range), t, np.inf))
    # rays against the payload's edges, for the robots close enough to reach it
    rows = np.flatnonzero(near_payload)
    if len(rows):
        o = origins[rows].reshape(-1, 2)
        dp = _ray_segments(o, dirs[rows].reshape(-1, 2), outline_world, np.roll(outline_world, -1, axis=0),
                           max_range)
        dp = np.where(shapely.contains_xy(payload_polygon_world, o[:, 0], o[:, 1]), 0.0, dp)
        out[rows] = np.minimum(out[rows], dp.reshape(len(rows), k))
    return out


class RabSample(NamedTuple):
    """What one receiver hears of one emitter in one tick (a tuple: the wire encoder takes it as it is)."""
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
        js = np.flatnonzero(heard[i])
        r = rng_ij[i, js]
        b = bear_ij[i, js]
        rb, bb = b_rng[i:i + 1], b_bear[i:i + 1]
        if noisy:
            r = np.maximum(0.0, r + rng.normal(0.0, range_noise, len(js)) if range_noise > 0 else r)
            b = wrap(b + rng.normal(0.0, bearing_noise, len(js))) if bearing_noise > 0 else b
            rb = np.maximum(0.0, rb + rng.normal(0.0, range_noise, 1)) if range_noise > 0 else rb
            bb = wrap(bb + rng.normal(0.0, bearing_noise, 1)) if bearing_noise > 0 else bb
        if drop > 0:
            keep = rng.random(len(js)) >= drop
            js, r, b = js[keep], r[keep], b[keep]
        row = [RabSample(names[j], rr, be, data[j]) for j, rr, be in zip(js.tolist(), r.tolist(), b.tolist())]
        if b_rng[i] <= rab_range:
            row.append(RabSample(beacon_name, float(rb[0]), float(bb[0]), b""))
        out.append(row)
    return out
