"""The foot-bot's range-and-bearing sensor, on ``/<robot>/rab`` as swarm_msgs/RangeAndBearing.

Every live robot within ``rab_range``, the payload's CoM beacon (sender ``payload``) and, in a transport run, the goal
beacon (sender ``goal``, at ``goal_x, goal_y`` in the world, heard within ``goal_range``): range [m], bearing in the
receiver's frame [rad], the sender's broadcast bytes. The controller gets the sequence of :class:`Reading`. The
simulator keeps a tick's readings as arrays (:class:`Row`) and encodes them in one numpy pass (:class:`Encoder`,
:func:`encode_many`): n² readings handled one by one in Python were most of a big swarm's sensing.
"""
from __future__ import annotations

import functools
import math
import struct
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import shapely

from swarm_core import cdr, footbot

NAME = "rab"
FIELD = "rab"
OPTIONAL = False
MSG_TYPE = "swarm_msgs/msg/RangeAndBearing"
BEACON = "payload"
GOAL = "goal"
SETTINGS = {
    "rab_range": (footbot.RAB_RANGE, "range-and-bearing range [m]"),
    "beacon_range": (0.0, "range [m] at which the payload's CoM beacon is heard; 0 = rab_range (a large payload's "
                          "beacon must reach its rim: swarm-launch sets it when it scales a preset up)"),
    "rab_range_noise": (0.0, "std of Gaussian range noise [m]"),
    "rab_bearing_noise": (0.0, "std of Gaussian bearing noise [rad]"),
    "rab_drop": (0.0, "probability that one range-and-bearing packet is lost"),
    "rab_occlusion": (False, "the payload blocks robot-to-robot range-and-bearing lines of sight"),
    "goal_x": (float("nan"), "[m] world x of the transport goal's beacon (sender 'goal'); NaN = no goal (issue #28)"),
    "goal_y": (float("nan"), "[m] world y of the transport goal's beacon"),
    "goal_range": (0.0, "range [m] at which the goal beacon is heard; 0 = everywhere (a lighthouse on the goal)"),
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


class Row(Sequence):
    """One receiver's readings of one tick, held as arrays (emitter indices, ranges, bearings, the beacon's): the
    simulator encodes them without a Python object per reading (:class:`Encoder`); anything else reads a
    sequence of :class:`Reading` (built once, on first use). Equal to a list of the same readings."""
    __slots__ = ("js", "r", "b", "beacon", "table", "_items")

    def __init__(self, js, r, b, beacon, table):
        self.js, self.r, self.b, self.beacon, self.table = js, r, b, beacon, table   # beacon: (range, bearing)|None
        self._items = None

    def _list(self) -> list:
        if self._items is None:
            names, data, beacon_name = self.table
            items = list(map(_MAKE, zip([names[j] for j in self.js.tolist()], self.r.tolist(), self.b.tolist(),
                                        [data[j] for j in self.js.tolist()])))
            if self.beacon is not None:
                items.append(Reading(beacon_name, self.beacon[0], self.beacon[1], b""))
            self._items = items
        return self._items

    def __len__(self):
        return len(self.js) + (self.beacon is not None)

    def __getitem__(self, k):
        return self._list()[k]

    def __iter__(self):
        return iter(self._list())

    def __eq__(self, other):
        return list(self) == list(other) if isinstance(other, Sequence) else NotImplemented

    __hash__ = None

    def __repr__(self):
        return f"Row({self._list()!r})"


def rows(names, poses, alive, data, beacon_xy, rng: np.random.Generator, rab_range: float,
         range_noise: float = 0.0, bearing_noise: float = 0.0, drop: float = 0.0,
         occluder=None, beacon_name: str = BEACON, beacon_range: float = 0.0, goal=None,
         goal_range: float = 0.0) -> list[Row]:
    """Per receiver: readings of every live emitter within ``rab_range`` and of the CoM beacon, as :class:`Row`.

    The beacon is heard within ``beacon_range`` (0: ``rab_range``). Bearings are in the receiver's frame,
    counter-clockwise from its front, wrapped to [-pi, pi]. ``occluder``: a
    shapely geometry (the payload, world frame) that blocks robot-to-robot lines of sight when given. ``goal``: the
    (x, y) of the transport goal's beacon, an emitter after the robots (index n of the table, name ``goal``, no bytes),
    heard within ``goal_range`` (0: everywhere), with the robots' noise and drops. Noise and drops draw from ``rng`` in
    a fixed order, so the same seed gives the same readings.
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
    table = (list(names), list(data), beacon_name)     # (a snapshot: the broadcasts change from tick to tick)
    if goal is not None:
        table = (table[0] + [GOAL], table[1] + [b""], beacon_name)
        gdiff = np.asarray(goal, float)[None, :] - xy
        g_rng = np.hypot(gdiff[:, 0], gdiff[:, 1])
        g_bear = wrap(np.arctan2(gdiff[:, 1], gdiff[:, 0]) - poses[:, 2])
        g_heard = g_rng <= goal_range if goal_range > 0 else np.ones(n, bool)
    out: list[Row] = []
    for i in range(n):
        js = np.flatnonzero(heard[i])
        r = rng_ij[i, js]
        b = bear_ij[i, js]
        if goal is not None and g_heard[i]:
            js, r, b = np.append(js, n), np.append(r, g_rng[i]), np.append(b, g_bear[i])
        rb, bb = b_rng[i:i + 1], b_bear[i:i + 1]
        if noisy:
            r = np.maximum(0.0, r + rng.normal(0.0, range_noise, len(js)) if range_noise > 0 else r)
            b = wrap(b + rng.normal(0.0, bearing_noise, len(js))) if bearing_noise > 0 else b
            rb = np.maximum(0.0, rb + rng.normal(0.0, range_noise, 1)) if range_noise > 0 else rb
            bb = wrap(bb + rng.normal(0.0, bearing_noise, 1)) if bearing_noise > 0 else bb
        if drop > 0:
            keep = rng.random(len(js)) >= drop
            js, r, b = js[keep], r[keep], b[keep]
        out.append(Row(js, r, b, (float(rb[0]), float(bb[0])) if b_rng[i] <= beacon_range else None, table))
    return out


def readings(*args, **kw) -> list[list[Reading]]:
    """:func:`rows` as lists of :class:`Reading`."""
    return [list(r) for r in rows(*args, **kw)]


def dropped(cfg) -> list:
    """What a dead receiver hears: nobody."""
    return []


def goal_of(cfg):
    """The transport goal's (x, y) in the world, or None (no goal: no goal beacon)."""
    return (cfg.goal_x, cfg.goal_y) if math.isfinite(cfg.goal_x) and math.isfinite(cfg.goal_y) else None


def simulate(scene, cfg, rng) -> list[Row]:
    return rows(scene.names, scene.poses, scene.alive, scene.rab_data, scene.com, rng, cfg.rab_range,
                cfg.rab_range_noise, cfg.rab_bearing_noise, cfg.rab_drop,
                scene.polygon if cfg.rab_occlusion else None, beacon_range=cfg.beacon_range,
                goal=scene.goal, goal_range=cfg.goal_range)


def value(reading: list[Reading]) -> list[Reading]:
    return reading


# ---- the wire ------------------------------------------------------------------------------------------------------
def encode(stamp, robot: str, reading) -> bytes:
    return cdr.encode_range_and_bearing(stamp, f"{robot}/base_link", reading)


class Encoder:
    """RangeAndBearing messages straight from a :class:`Row`'s arrays, byte for byte what
    :func:`swarm_core.cdr.encode_range_and_bearing` writes, with no Python step per reading.

    A reading is [sender: u32 length, bytes, NUL][pad to 8][range, bearing: f64][data: u32 length, bytes][pad to 4].
    Its start is 4-aligned, so it starts at 0 or 4 mod 8, and where the next one starts mod 8 depends only on this
    one's data length: each emitter has two templates (one per start), the floats at a known place in each. A
    message is the header, then the templates gathered in order (numpy), the floats written in. One encoder per
    tick's broadcast table (the emitters' names and bytes), shared by every receiver of that tick."""
    _last = None

    _records: dict = {}          # (name, bytes) -> that emitter's two templates (the same most ticks)

    @classmethod
    def of(cls, table) -> Encoder:
        last = cls._last
        if last is None or (last.table is not table and last.table != table):
            cls._last = cls(table)
        return cls._last

    @classmethod
    def _record(cls, name: str, d: bytes):
        got = cls._records.get((name, d))
        if got is None:
            sname = cdr.cdr_string(name)
            t = (-len(d)) % 4
            recs, fpos = [], []
            for start in (0, 4):
                pad = (-(start + len(sname))) % 8
                recs.append(sname + bytes(pad) + bytes(16) + struct.pack("<I", len(d)) + d + bytes(t))
                fpos.append(len(sname) + pad)
            got = (recs, fpos, t, (20 + len(d) + t) % 8 // 4)      # next start: 0 or 4 mod 8, as 0/1
            if len(cls._records) > 100_000:
                cls._records.clear()
            cls._records[(name, d)] = got
        return got

    def __init__(self, table):
        self.table = table
        names, data, beacon_name = table
        recs = [self._record(name, bytes(d)) for name, d in zip(names, data)] + [self._record(beacon_name, b"")]
        lens = np.array([[len(a), len(b)] for (a, b), _, _, _ in recs])
        self.pool = np.frombuffer(b"".join(x for rr, _, _, _ in recs for x in rr), np.uint8)
        self.starts = (np.cumsum(lens.ravel()) - lens.ravel()).reshape(-1, 2)
        self.lens = lens
        self.fpos = np.array([f for _, f, _, _ in recs])
        self.trail = np.array([t for _, _, t, _ in recs])
        self.nxt = np.array([x for _, _, _, x in recs])
        self.beacon = len(recs) - 1      # the beacon is emitter n

    def encode(self, stamp, frame_ids: list, rows: list) -> list:
        """The messages of ``rows`` (one per receiver, frames ``frame_ids``), in one pass over every reading."""
        heads = [cdr.range_and_bearing_head(stamp, f, len(row)) for f, row in zip(frame_ids, rows)]
        counts = np.fromiter(map(len, rows), np.intp, len(rows))
        total = int(counts.sum())
        if not total:
            return heads
        seq, r, b = np.empty(total, np.intp), np.empty(total), np.empty(total)
        k = 0
        for row, c in zip(rows, counts.tolist()):
            m = len(row.js)
            seq[k:k + m], r[k:k + m], b[k:k + m] = row.js, row.r, row.b
            if row.beacon is not None:
                seq[k + m], (r[k + m], b[k + m]) = self.beacon, row.beacon
            k += c
        first = np.cumsum(counts) - counts                                # each row's first reading
        has = counts > 0
        s = np.empty(total, np.intp)
        s[1:] = self.nxt[seq[:-1]]
        s[first[has]] = [(len(h) - 4) % 8 // 4 for h, c in zip(heads, counts) if c]  # (offsets after encapsulation)
        lens = self.lens[seq, s]
        last = first[has] + counts[has] - 1
        lens[last] -= self.trail[seq[last]]                               # no padding after a row's last reading
        offs = np.cumsum(lens) - lens
        size = int(offs[-1] + lens[-1])
        body = self.pool[np.repeat(self.starts[seq, s] - offs, lens) + np.arange(size)]
        floats = np.column_stack([r, b]).astype("<f8").view(np.uint8).reshape(-1, 16)
        body[(offs + self.fpos[seq, s])[:, None] + np.arange(16)] = floats
        raw = body.tobytes()
        ends = np.append(offs[first[has]], size).tolist()
        out, j = [], 0
        for h, c in zip(heads, counts.tolist()):
            if c:
                out.append(h + raw[ends[j]:ends[j + 1]])
                j += 1
            else:
                out.append(h)
        return out


def encode_many(stamp, robots: list, readings: list) -> list:
    """The messages of every robot's readings of one tick (None where ``readings`` has None), byte for byte
    :func:`encode`'s, in one pass (:class:`Encoder`) when they are :class:`Row` of one table."""
    idx = [i for i, r in enumerate(readings) if r is not None]
    out = [None] * len(readings)
    rows = [readings[i] for i in idx]
    if rows and all(isinstance(r, Row) and r.table is rows[0].table for r in rows):
        for i, m in zip(idx, Encoder.of(rows[0].table).encode(stamp, [f"{robots[i]}/base_link" for i in idx], rows)):
            out[i] = m
    else:
        for i in idx:
            out[i] = encode(stamp, robots[i], readings[i])
    return out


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
