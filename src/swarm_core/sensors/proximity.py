"""The foot-bot's 24-ray proximity ring (ARGoS reading model), on ``/<robot>/proximity`` as sensor_msgs/LaserScan.

``ranges`` = rim-to-obstacle distance along each ray [m] (inf = nothing within 0.1 m), ``intensities`` = the ARGoS
readings in [0, 1]; frame ``<robot>/base_link``. The controller gets the 24 readings.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import shapely

from swarm_core import cdr, footbot

NAME = "proximity"
FIELD = "proximity"
OPTIONAL = False
MSG_TYPE = "sensor_msgs/msg/LaserScan"
SETTINGS = {"proximity_noise": (0.0, "amplitude of uniform noise added to proximity readings")}
ANGLES = np.asarray(footbot.PROXIMITY_ANGLES)
INCREMENT = math.pi / 12


class Ring(NamedTuple):
    """One robot's ring in one tick."""
    distances: np.ndarray    # 24 rim-to-obstacle distances [m], inf = no hit
    intensities: np.ndarray  # 24 ARGoS readings in [0, 1]
    scan_time: float         # the tick period [s]


def enabled(cfg) -> bool:
    return True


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


def distances(poses: np.ndarray, outline_world: np.ndarray, payload_polygon_world, near_payload: np.ndarray,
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


def simulate(scene, cfg, rng) -> list[Ring]:
    dist = distances(scene.poses, scene.outline, scene.polygon, scene.rim < footbot.PROXIMITY_RANGE + 1e-3)
    prox = readings_from_distances(dist)
    if cfg.proximity_noise > 0:
        prox = np.clip(prox + rng.uniform(-cfg.proximity_noise, cfg.proximity_noise, prox.shape), 0.0, 1.0)
    return [Ring(d, p, cfg.period) for d, p in zip(dist, prox)]


def dropped(cfg) -> Ring:
    """What a dead ring reads: nothing on any ray."""
    return Ring(np.full(len(ANGLES), np.inf), np.zeros(len(ANGLES)), cfg.period)


def value(reading: Ring):
    return reading.intensities


# ---- the wire ------------------------------------------------------------------------------------------------------
def encode(stamp, robot: str, r: Ring) -> bytes:
    return cdr.encode_laser_scan(stamp, f"{robot}/base_link", ANGLES[0], ANGLES[-1], INCREMENT, 0.0, r.scan_time,
                                 0.0, footbot.PROXIMITY_RANGE, r.distances, r.intensities)


def decode(data: bytes):
    stamp, _, _, intensities = cdr.decode_laser_scan(data)
    return stamp, intensities.tolist()


def to_message(stamp, robot: str, r: Ring):
    from sensor_msgs.msg import LaserScan
    s = LaserScan()
    s.header.stamp.sec, s.header.stamp.nanosec = stamp
    s.header.frame_id = f"{robot}/base_link"
    s.angle_min, s.angle_max, s.angle_increment = float(ANGLES[0]), float(ANGLES[-1]), INCREMENT
    s.range_min, s.range_max = 0.0, footbot.PROXIMITY_RANGE
    s.scan_time = float(r.scan_time)
    s.ranges = r.distances.tolist()
    s.intensities = r.intensities.tolist()
    return s


def from_message(msg):
    return (msg.header.stamp.sec, msg.header.stamp.nanosec), list(msg.intensities)
