"""The foot-bot's range-and-bearing sensor, on ``/<robot>/rab`` as swarm_msgs/RangeAndBearing.

Every live robot within ``rab_range`` and the payload's CoM beacon (sender ``payload``): range [m], bearing in the
receiver's frame [rad], the sender's broadcast bytes. The controller gets the list of :class:`Reading`.
"""
from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np
import shapely

from swarm_core import cdr, footbot

NAME = "rab"
FIELD = "rab"
OPTIONAL = False
MSG_TYPE = "swarm_msgs/msg/RangeAndBearing"
BEACON = "payload"
SETTINGS = {
    "rab_range": (footbot.RAB_RANGE, "range-and-bearing range [m]"),
    "beacon_range": (0.0, "range [m] at which the payload's CoM beacon is heard; 0 = rab_range (a large payload's "
                          "beacon must reach its rim: swarm-launch sets it when it scales a preset up)"),
    "rab_range_noise": (0.0, "std of Gaussian range noise [m]"),
    "rab_bearing_noise": (0.0, "std of Gaussian bearing noise [rad]"),
    "rab_drop": (0.0, "probability that one range-and-bearing packet is lost"),
    "rab_occlusion": (False, "the payload blocks robot-to-robot range-and-bearing lines of sight"),
}


class Reading(NamedTuple):
    """What one receiver hears of one emitter in one tick: emitter name, range [m], bearing in the receiver's
    base_link [rad], broadcast bytes (a tuple: the wire encoder takes it as it is)."""
    sender: str
    range: float
    bearing: float
    data: bytes = b""


_MAKE = functools.partial(tuple.__new__, Reading)     # Reading from a 4-tuple, in C (Reading._make is Python)


def enabled(cfg) -> bool:
    return True


def wrap(a):
    return (np.asarray(a) + math.pi) % (2 * math.pi) - math.pi


def readings(names, poses, alive, data, beacon_xy, rng: np.random.Generator, rab_range: float,
             range_noise: float = 0.0, bearing_noise: float = 0.0, drop: float = 0.0,
             occluder=None, beacon_name: str = BEACON, beacon_range: float = 0.0) -> list[list[Reading]]:
    """Per receiver: readings of every live emitter within ``rab_range`` and of the CoM beacon.

    The beacon is heard within ``beacon_range`` (0: ``rab_range``). Bearings are in the receiver's frame,
    counter-clockwise from its front, wrapped to [-pi, pi]. ``occluder``: a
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
    beacon_range = beacon_range if beacon_range > 0 else rab_range
    noisy = range_noise > 0 or bearing_noise > 0
    names_arr, data_arr = np.empty(n, object), np.empty(n, object)
    names_arr[:], data_arr[:] = names, data
    make = _MAKE                          # (n² times per tick)
    out: list[list[Reading]] = []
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
        row = list(map(make, zip(names_arr[js].tolist(), r.tolist(), b.tolist(), data_arr[js].tolist())))
        if b_rng[i] <= beacon_range:
            row.append(Reading(beacon_name, float(rb[0]), float(bb[0]), b""))
        out.append(row)
    return out


def dropped(cfg) -> list:
    """What a dead receiver hears: nobody."""
    return []


def simulate(scene, cfg, rng) -> list[list[Reading]]:
    return readings(scene.names, scene.poses, scene.alive, scene.rab_data, scene.com, rng, cfg.rab_range,
                    cfg.rab_range_noise, cfg.rab_bearing_noise, cfg.rab_drop,
                    scene.polygon if cfg.rab_occlusion else None, beacon_range=cfg.beacon_range)


def value(reading: list[Reading]) -> list[Reading]:
    return reading


# ---- the wire ------------------------------------------------------------------------------------------------------
def encode(stamp, robot: str, reading: list[Reading]) -> bytes:
    return cdr.encode_range_and_bearing(stamp, f"{robot}/base_link", reading)


def decode(data: bytes):
    stamp, _, rows = cdr.decode_range_and_bearing(data)
    return stamp, list(map(_MAKE, rows))


def to_message(stamp, robot: str, reading: list[Reading]):
    from swarm_msgs.msg import RabReading, RangeAndBearing
    m = RangeAndBearing()
    m.header.stamp.sec, m.header.stamp.nanosec = stamp
    m.header.frame_id = f"{robot}/base_link"
    m.readings = [RabReading(sender=r.sender, range=r.range, bearing=r.bearing, data=r.data) for r in reading]
    return m


def from_message(msg):
    return ((msg.header.stamp.sec, msg.header.stamp.nanosec),
            [Reading(r.sender, r.range, r.bearing, bytes(r.data)) for r in msg.readings])
