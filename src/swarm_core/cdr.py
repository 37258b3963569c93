"""The lockstep hot path's messages in their wire format (CDR, little endian, as rmw_fastrtps serializes them).

Publishing bytes and subscribing with ``raw=True`` skips rclpy's conversion between Python message objects and C
structs, which costs more than DDS itself for the per-robot, per-tick messages (a RangeAndBearing becomes eleven
Python objects on every receive). Only the simulator <-> agent topics use this; everything else, and every other
tool (recorder, replay, rosbags, Foxglove), sees ordinary messages: the bytes are exactly what rclpy would send,
which ``tests/test_cdr.py`` checks against ``rclpy.serialization`` for every type here.

Pure Python (struct, numpy); no rclpy import. Stamps are (sec, nanosec) pairs.
"""
from __future__ import annotations

import struct

import numpy as np

ENCAPSULATION = b"\x00\x01\x00\x00"      # CDR_LE, no options

_HEAD = struct.Struct("<iII")             # stamp.sec, stamp.nanosec, frame_id length
_U32 = struct.Struct("<I")
_U64 = struct.Struct("<Q")
_F64 = struct.Struct("<dd")
_SCAN = struct.Struct("<7f")
_TWIST = struct.Struct("<6d")


class CdrError(ValueError):
    """Bytes that are not the expected message."""


def _pad(n: int, align: int) -> int:
    return (-n) % align


class _Writer:
    __slots__ = ("b",)

    def __init__(self):
        self.b = bytearray(ENCAPSULATION)

    def align(self, n: int):
        self.b += b"\x00" * _pad(len(self.b) - 4, n)

    def header(self, stamp, frame_id: str):
        f = frame_id.encode()
        self.b += _HEAD.pack(stamp[0], stamp[1], len(f) + 1)
        self.b += f + b"\x00"

    def string(self, s: str):
        self.align(4)
        f = s.encode()
        self.b += _U32.pack(len(f) + 1)
        self.b += f + b"\x00"

    def octets(self, data: bytes):
        self.align(4)
        self.b += _U32.pack(len(data))
        self.b += data

    def floats32(self, values: np.ndarray):
        self.align(4)
        self.b += _U32.pack(len(values))
        self.b += np.asarray(values, dtype="<f4").tobytes()


class _Reader:
    __slots__ = ("m", "p")

    def __init__(self, data: bytes):
        if len(data) < 4 or data[:2] != ENCAPSULATION[:2]:
            raise CdrError("not little-endian CDR (bad encapsulation header)")
        self.m = memoryview(data)
        self.p = 4

    def align(self, n: int):
        self.p += _pad(self.p - 4, n)

    def unpack(self, st: struct.Struct):
        v = st.unpack_from(self.m, self.p)
        self.p += st.size
        return v

    def header(self):
        sec, nsec, n = self.unpack(_HEAD)
        frame = bytes(self.m[self.p:self.p + n - 1]).decode()
        self.p += n
        return (sec, nsec), frame

    def string(self) -> str:
        self.align(4)
        (n,) = self.unpack(_U32)
        s = bytes(self.m[self.p:self.p + n - 1]).decode()
        self.p += n
        return s

    def octets(self) -> bytes:
        self.align(4)
        (n,) = self.unpack(_U32)
        out = bytes(self.m[self.p:self.p + n])
        self.p += n
        return out

    def floats32(self) -> np.ndarray:
        self.align(4)
        (n,) = self.unpack(_U32)
        out = np.frombuffer(self.m, dtype="<f4", count=n, offset=self.p)
        self.p += 4 * n
        return out

    def check(self, what: str):
        if self.p > len(self.m):
            raise CdrError(f"truncated {what}")


def _decoder(what: str):
    """Wrap ``read(reader) -> fields``: bytes that are not a ``what`` raise CdrError naming it, never struct.error."""
    def wrap(read):
        def decode(data: bytes):
            try:
                r = _Reader(data)
                out = read(r)
            except (struct.error, ValueError, UnicodeDecodeError) as exc:
                raise CdrError(f"bad {what}: {exc}") from None
            r.check(what)
            return out
        decode.__name__, decode.__doc__ = read.__name__, read.__doc__
        return decode
    return wrap


# ---- sensor_msgs/LaserScan ----------------------------------------------------------------------------------------
@_decoder("message header")
def header_stamp(r: _Reader) -> tuple[int, int]:
    """The (sec, nanosec) header stamp of any serialized message that begins with a std_msgs/Header, without
    decoding the rest."""
    sec, nanosec, _ = r.unpack(_HEAD)
    return sec, nanosec


def encode_laser_scan(stamp, frame_id: str, angle_min: float, angle_max: float, angle_increment: float,
                      time_increment: float, scan_time: float, range_min: float, range_max: float,
                      ranges, intensities) -> bytes:
    w = _Writer()
    w.header(stamp, frame_id)
    w.align(4)
    w.b += _SCAN.pack(angle_min, angle_max, angle_increment, time_increment, scan_time, range_min, range_max)
    w.floats32(ranges)
    w.floats32(intensities)
    return bytes(w.b)


@_decoder("LaserScan")
def decode_laser_scan(r: _Reader):
    """-> (stamp, frame_id, ranges, intensities); the float fields between are skipped."""
    stamp, frame = r.header()
    r.align(4)
    r.p += _SCAN.size
    return stamp, frame, r.floats32(), r.floats32()


# ---- swarm_msgs/RangeAndBearing -----------------------------------------------------------------------------------
_ZEROS = [b"\x00" * k for k in range(8)]
_STRINGS: dict = {}          # sender name -> its CDR string (length, bytes, NUL): the same few names every tick


def _cdr_string(s: str) -> bytes:
    out = _STRINGS.get(s)
    if out is None:
        f = s.encode()
        out = _U32.pack(len(f) + 1) + f + b"\x00"
        if len(_STRINGS) < 100_000:
            _STRINGS[s] = out
    return out


def cdr_string(s: str) -> bytes:
    """A CDR string (u32 length with the NUL, the bytes, NUL), unaligned."""
    return _cdr_string(s)


def range_and_bearing_head(stamp, frame_id: str, count: int) -> bytes:
    """A RangeAndBearing message up to its readings: encapsulation, header, the readings' count."""
    w = _Writer()
    w.header(stamp, frame_id)
    w.align(4)
    w.b += _U32.pack(count)
    return bytes(w.b)


def encode_range_and_bearing(stamp, frame_id: str, readings) -> bytes:
    """``readings``: (sender, range, bearing, data) tuples or objects with those attributes in that order.

    The simulator's hottest encoder (one reading per robot heard, per robot, per tick): inlined, with the senders'
    strings cached. Offsets count from the end of the 4-byte encapsulation header."""
    b = bytearray(range_and_bearing_head(stamp, frame_id, len(readings)))
    zeros, pack2, pack1, string = _ZEROS, _F64.pack, _U32.pack, _cdr_string
    for sender, rng, bearing, data in readings:
        b += zeros[(4 - len(b)) % 4]            # (len(b) - 4) aligned to 4
        b += string(sender)
        b += zeros[(4 - len(b)) % 8]            # ... to 8
        b += pack2(rng, bearing)
        b += pack1(len(data))                   # 8-aligned here, so 4-aligned: no padding
        b += data
    return bytes(b)


class _Interned(dict):
    """bytes -> their value, made once (``make``) and kept; cleared past ``limit`` entries (foreign bytes). A dict
    rather than ``functools.lru_cache``: ``map`` over its ``__getitem__`` took 0.39 against 0.83 ms for a 100-robot
    tick's 9000 senders."""

    def __init__(self, make, limit: int = 100_000):
        super().__init__()
        self.make, self.limit = make, limit

    def __missing__(self, key):
        if len(self) > self.limit:
            self.clear()
        v = self[key] = self.make(key)
        return v


_SENDERS = _Interned(bytes.decode)                                # a sender's name bytes -> its str
_DATA4 = _Interned(lambda v: v.to_bytes(4, "little"))             # 4 broadcast bytes as a uint32 -> the bytes
_RUN_DTYPES: dict = {}
RUN_MIN = 12     # readings of one shape in a row that numpy decodes at once (fewer: one Python step each, faster)


def _run_dtype(k: int, d: int, at: int, size: int) -> np.dtype:
    """A reading of a ``k``-byte sender and ``d`` bytes of data, its floats ``at`` bytes in, ``size`` bytes long."""
    key = (k, d, at, size)
    got = _RUN_DTYPES.get(key)
    if got is None:
        fields = [("k", "<u4", 0), ("s", f"S{k - 1}", 4), ("rb", ("<f8", 2), at), ("d", "<u4", at + 16)]
        if d:
            fields.append(("x", f"V{d}", at + 20))
        names, formats, offsets = zip(*fields)
        got = _RUN_DTYPES[key] = np.dtype({"names": list(names), "formats": list(formats),
                                           "offsets": list(offsets), "itemsize": size})
    return got


@_decoder("RangeAndBearing")
def decode_range_and_bearing(r: _Reader):
    """-> (stamp, frame_id, [(sender, range, bearing, data), ...]). A reading is [sender: u32 length, bytes, NUL]
    [pad to 8][range, bearing: f64][data: u32 length, bytes], 4-aligned. Readings of one shape (sender and data
    lengths) in a row lie at a fixed stride, and the simulator sends them so (by emitter: fb0-fb9, fb10-fb99, ...):
    a run of RUN_MIN or more is read by numpy as one structured array, without a Python step per reading (the
    100-robot messages of a tick: 3.5 against 5.6 ms); the readings between runs one by one."""
    stamp, frame = r.header()
    r.align(4)
    (n,) = r.unpack(_U32)
    p = r.p
    raw = bytes(r.m)
    size = len(raw)
    unpack1, unpack2 = _U32.unpack_from, _F64.unpack_from
    out = []
    i = retry = 0
    while i < n:
        p += (4 - p) % 4
        (k,) = unpack1(raw, p)
        q = p + 4 + k
        q += (4 - q) % 8                        # (q - 4) aligned to 8
        (d,) = unpack1(raw, q + 16)
        e = q + 20 + d
        if n - i >= RUN_MIN and k > 1 and i >= retry:
            stride = e + (4 - e) % 4 - p
            m = min(n - i, (size - p) // stride) if stride % 8 == 0 else 0
        else:
            m = 0
        if m >= RUN_MIN:                        # the next m readings at this stride, if their shape is the same
            rec = np.frombuffer(raw, _run_dtype(k, d, q - p, stride), m, p)
            other = (rec["k"] != k) | (rec["d"] != d)
            run = int(other.argmax()) if other.any() else m
            rec = rec[:run]
            senders = map(_SENDERS.__getitem__, rec["s"].tolist())
            if d == 0:
                data = [b""] * run
            elif d == 4:
                data = map(_DATA4.__getitem__, rec["x"].view("<u4").tolist())
            else:
                blob = rec["x"].tobytes()
                data = [blob[j:j + d] for j in range(0, run * d, d)]
            rb = rec["rb"]
            out += zip(senders, rb[:, 0].tolist(), rb[:, 1].tolist(), data)
            i += run
            p += run * stride
            if run < RUN_MIN:                   # shapes that alternate: one by one for a while
                retry = i + RUN_MIN
            continue
        rng, bearing = unpack2(raw, q)
        out.append((_SENDERS[raw[p + 4:p + 3 + k]], rng, bearing, raw[q + 20:e]))
        p = e
        i += 1
    r.p = p
    if p > size:
        raise CdrError("truncated RangeAndBearing")
    return stamp, frame, out


# ---- geometry_msgs/TwistStamped -----------------------------------------------------------------------------------
def _twist_stamped(stamp, frame_id: str, linear, angular) -> _Writer:
    """A header and a twist (8-byte aligned): TwistStamped, and the start of Actuation."""
    w = _Writer()
    w.header(stamp, frame_id)
    w.align(8)
    w.b += _TWIST.pack(*linear, *angular)
    return w


def _read_twist_stamped(r: _Reader):
    stamp, frame = r.header()
    r.align(8)
    v = r.unpack(_TWIST)
    return stamp, frame, v[:3], v[3:]


def encode_twist_stamped(stamp, frame_id: str, linear=(0.0, 0.0, 0.0), angular=(0.0, 0.0, 0.0)) -> bytes:
    return bytes(_twist_stamped(stamp, frame_id, linear, angular).b)


@_decoder("TwistStamped")
def decode_twist_stamped(r: _Reader):
    """-> (stamp, frame_id, (vx, vy, vz), (wx, wy, wz))."""
    return _read_twist_stamped(r)


# ---- swarm_msgs/RabData -------------------------------------------------------------------------------------------
def encode_rab_data(stamp, frame_id: str, data: bytes) -> bytes:
    w = _Writer()
    w.header(stamp, frame_id)
    w.octets(bytes(data))
    return bytes(w.b)


@_decoder("RabData")
def decode_rab_data(r: _Reader):
    """-> (stamp, frame_id, data)."""
    stamp, frame = r.header()
    return stamp, frame, r.octets()


# ---- swarm_msgs/Actuation -----------------------------------------------------------------------------------------
def encode_actuation(stamp, frame_id: str, linear=(0.0, 0.0, 0.0), angular=(0.0, 0.0, 0.0), data: bytes = b"",
                     gripper: bool = False) -> bytes:
    """Actuation is a TwistStamped followed by the broadcast bytes and the gripper (a bool), padded to 4 bytes as
    the DDS wire carries it (Fast DDS pads every payload so: a bundle's packet must be the bytes a reader of the
    robot's own topic gets, so that a bag is the same either way)."""
    w = _twist_stamped(stamp, frame_id, linear, angular)
    w.octets(bytes(data))
    w.b.append(1 if gripper else 0)
    w.b += bytes(_pad(len(w.b), 4))
    return bytes(w.b)


@_decoder("Actuation")
def decode_actuation(r: _Reader):
    """-> (stamp, frame_id, (vx, vy, vz), (wx, wy, wz), rab_data, gripper). (An Actuation of the bags recorded before
    the gripper, issue #28, ends after the bytes: gripper False.)"""
    head = (*_read_twist_stamped(r), r.octets())
    gripper = r.p < len(r.m) and r.m[r.p] != 0
    r.p = min(r.p + 1, len(r.m))
    return (*head, bool(gripper))


# ---- swarm_msgs/AgentStatus --------------------------------------------------------------------------------------
def encode_agent_status(stamp, frame_id: str, robot: str, state: int, state_name: str, ready: bool, cycle: int,
                        contact: bool, com_error_estimate: float) -> bytes:
    """An agent's heartbeat, sent once a sim second and on each change of state. Serialized here: 2.7 against 6.3 µs
    a publish with rclpy's AgentStatus object (no readers). Most of what a heartbeat costs an agent process (py-spy:
    up to 18 % of its time at 50-100 robots) is DDS delivering it to its readers, which this does not change."""
    w = _Writer()
    w.header(stamp, frame_id)
    w.string(robot)
    w.b.append(state & 0xFF)
    w.string(state_name)
    w.b.append(1 if ready else 0)
    w.align(4)
    w.b += _U32.pack(cycle)
    w.b.append(1 if contact else 0)
    w.align(8)
    w.b += struct.pack("<d", com_error_estimate)
    return bytes(w.b)


@_decoder("AgentStatus")
def agent_status_robot(r: _Reader) -> str:
    """The robot of a serialized AgentStatus, without decoding the rest (the launcher keeps the latest per robot and
    decodes it only when its progress line reads it)."""
    r.header()
    return r.string()


# ---- nav_msgs/Odometry --------------------------------------------------------------------------------------------
_ODOM = struct.Struct("<7d36d6d36d")


def encode_odometry(stamp, frame_id: str, child_frame_id: str, position=(0.0, 0.0, 0.0),
                    orientation=(0.0, 0.0, 0.0, 1.0), linear=(0.0, 0.0, 0.0), angular=(0.0, 0.0, 0.0)) -> bytes:
    """Pose and twist without covariance (zeros), as the positioning sensor sends it."""
    w = _Writer()
    w.header(stamp, frame_id)
    w.string(child_frame_id)
    w.align(8)
    w.b += _ODOM.pack(*position, *orientation, *([0.0] * 36), *linear, *angular, *([0.0] * 36))
    return bytes(w.b)


@_decoder("Odometry")
def decode_odometry(r: _Reader):
    """-> (stamp, frame_id, child_frame_id, (x, y, z), (qx, qy, qz, qw), (vx, vy, vz), (wx, wy, wz))."""
    stamp, frame = r.header()
    child = r.string()
    r.align(8)
    v = r.unpack(_ODOM)
    return stamp, frame, child, v[0:3], v[3:7], v[43:46], v[46:49]


# ---- swarm_msgs/SwarmState ---------------------------------------------------------------------------------------
_NAMES: dict = {}        # (robot names, start offset mod 8) -> their string[] bytes: the same every tick of a run


def _string_array(w: _Writer, names) -> None:
    w.align(4)
    key = (tuple(names), (len(w.b) - 4) % 8)
    got = _NAMES.get(key)
    if got is None:
        sub = _Writer()
        sub.b = bytearray(b"\x00" * (4 + key[1]))        # the same alignment as where it goes
        sub.b += _U32.pack(len(names))
        for n in names:
            sub.string(n)
        got = bytes(sub.b[4 + key[1]:])
        if len(_NAMES) > 64:
            _NAMES.clear()
        _NAMES[key] = got
    w.b += got


def _octet_array(w: _Writer, values) -> None:
    w.align(4)
    v = np.asarray(values, dtype=np.uint8)
    w.b += _U32.pack(len(v))
    w.b += v.tobytes()


def encode_swarm_state(stamp, frame_id: str, tick: int, robots, poses, contact, failed, status, payload_pose, com,
                       com_error: float, viable: bool, stability_margin: float, load_shares, live_com_error: float,
                       live_viable: bool, payload_drift: float) -> bytes:
    """swarm_msgs/SwarmState (every tick on /swarm/state): ``poses`` n x 3 (x, y, theta), ``payload_pose`` (x, y,
    theta), ``com`` (x, y); the rest as the message names them."""
    w = _Writer()
    w.header(stamp, frame_id)
    w.align(8)
    w.b += _U64.pack(tick)
    _string_array(w, robots)
    w.align(4)
    p = np.asarray(poses, dtype="<f8").reshape(-1, 3)
    w.b += _U32.pack(len(p))
    w.align(8)
    w.b += p.tobytes()
    _octet_array(w, contact)
    _octet_array(w, failed)
    _octet_array(w, status)
    w.align(8)
    w.b += struct.pack("<6dd?", *map(float, payload_pose), float(com[0]), float(com[1]), 0.0, com_error, viable)
    w.align(8)
    w.b += struct.pack("<d", stability_margin)
    w.align(4)
    shares = np.asarray(load_shares, dtype="<f8")
    w.b += _U32.pack(len(shares))
    w.align(8)
    w.b += shares.tobytes()
    w.align(8)
    w.b += struct.pack("<d?", live_com_error, live_viable)
    w.align(8)
    w.b += struct.pack("<d", payload_drift)
    return bytes(w.b)


@_decoder("SwarmState")
def swarm_state_tick(r: _Reader) -> int:
    """The tick of a serialized swarm_msgs/SwarmState, without decoding the rest (the recorder reads it every tick)."""
    r.header()
    r.align(8)
    (tick,) = r.unpack(_U64)
    return tick


# ---- tf2_msgs/TFMessage -------------------------------------------------------------------------------------------
_TRANSFORM = struct.Struct("<7d")


def encode_tf_message(transforms) -> bytes:
    """``transforms``: (stamp, parent frame, child frame, (x, y, z), (qx, qy, qz, qw)) tuples."""
    w = _Writer()
    w.b += _U32.pack(len(transforms))
    for stamp, parent, child, xyz, quat in transforms:
        w.align(4)
        w.header(stamp, parent)
        w.string(child)
        w.align(8)
        w.b += _TRANSFORM.pack(*xyz, *quat)
    return bytes(w.b)


@_decoder("TFMessage")
def decode_tf_message(r: _Reader):
    """-> [(stamp, parent frame, child frame, (x, y, z), (qx, qy, qz, qw)), ...]."""
    (n,) = r.unpack(_U32)
    out = []
    for _ in range(n):
        r.align(4)
        stamp, parent = r.header()
        child = r.string()
        r.align(8)
        v = r.unpack(_TRANSFORM)
        out.append((stamp, parent, child, v[:3], v[3:]))
    return out


# ---- visualization_msgs/MarkerArray -------------------------------------------------------------------------------
_I3 = struct.Struct("<3i")
_POSE_SCALE = struct.Struct("<10d")       # pose (position, orientation), scale
_COLOR_LIFE = struct.Struct("<4fiIB")     # color (r, g, b, a), lifetime (sec, nanosec), frame_locked
_ZERO = struct.Struct("<I")


def encode_marker_array(stamp, frame_id: str, markers) -> bytes:
    """``markers``: (ns, id, type, action, pose (x, y, z, qx, qy, qz, qw), scale (x, y, z), color (r, g, b, a),
    points [(x, y, z), ...], text) tuples; every marker stamped ``stamp`` in ``frame_id``, no lifetime, no colours
    per point, texture, UV coordinates or mesh (what a scene of discs, lines and labels needs)."""
    w = _Writer()
    w.b += _U32.pack(len(markers))
    for ns, mid, kind, action, pose, scale, color, points, text in markers:
        w.align(4)
        w.header(stamp, frame_id)
        w.string(ns)
        w.align(4)
        w.b += _I3.pack(mid, kind, action)
        w.align(8)
        w.b += _POSE_SCALE.pack(*pose, *scale)
        w.b += _COLOR_LIFE.pack(*color, 0, 0, 0)
        w.align(4)
        w.b += _U32.pack(len(points))
        if points:
            w.align(8)
            w.b += np.asarray(points, dtype="<f8").tobytes()
        w.align(4)
        w.b += _MARKER_MIDDLE
        w.string(text)
        w.b += _MARKER_TAIL[(len(w.b) - 4) % 4]
    return bytes(w.b)


def _constant(fill, start: int = 0) -> bytes:
    """The bytes ``fill(writer)`` writes from a position ``start`` (mod 4) past an aligned one."""
    w = _Writer()
    w.b += b"\x00" * start
    fill(w)
    return bytes(w.b[4 + start:])


def _middle(w):
    w.b += _ZERO.pack(0)                      # colors[]
    w.string("")                              # texture_resource
    w.align(4)
    w.header((0, 0), "")                      # texture: sensor_msgs/CompressedImage
    w.string("")                              #   format
    w.octets(b"")                             #   data
    w.align(4)
    w.b += _ZERO.pack(0)                      # uv_coordinates[]


def _tail(w):
    w.string("")                              # mesh_resource
    w.string("")                              # mesh_file.filename
    w.octets(b"")                             # mesh_file.data
    w.b += b"\x00"                            # mesh_use_embedded_materials


# between points[] and text, and after text, a Marker of ours is the same bytes every time (only 4-byte alignment
# happens there, so the tail depends only on the position mod 4)
_MARKER_MIDDLE = _constant(_middle)
_MARKER_TAIL = [_constant(_tail, k) for k in range(4)]


# ---- swarm_msgs/Bundle --------------------------------------------------------------------------------------------
def encode_bundle(stamp, group: str, topics, types, packets) -> bytes:
    """Packets (serialized messages) of one tick in one swarm_msgs/Bundle; ``topics``/``types``: one per packet."""
    w = _Writer()
    w.header(stamp, group)
    b = w.b
    for names in (topics, types):
        b += zeros_to(len(b), 4)
        b += _U32.pack(len(names))
        for s in names:
            b += zeros_to(len(b), 4)
            b += _cdr_string(s)
    b += zeros_to(len(b), 4)
    ends, end = [], 0
    for p in packets:
        end += len(p)
        ends.append(end)
    b += _U32.pack(len(ends))
    b += struct.pack(f"<{len(ends)}I", *ends)
    b += _U32.pack(end)
    b += b"".join(packets)
    return bytes(b)


def zeros_to(n: int, align: int) -> bytes:
    """The padding that aligns an encoder's buffer of ``n`` bytes (the 4-byte encapsulation header included)."""
    return _ZEROS[(-(n - 4)) % align]


@_decoder("Bundle")
def decode_bundle(r: _Reader):
    """-> (stamp, group, [(topic, type, packet bytes), ...])."""
    stamp, group = r.header()
    r.align(4)
    topics = [r.string() for _ in range(r.unpack(_U32)[0])]
    r.align(4)
    types = [r.string() for _ in range(r.unpack(_U32)[0])]
    r.align(4)
    (n,) = r.unpack(_U32)
    ends = struct.unpack_from(f"<{n}I", r.m, r.p)
    r.p += 4 * n
    data = r.octets()
    if len(topics) != n or len(types) != n or (n and ends[-1] != len(data)) or list(ends) != sorted(ends):
        raise CdrError("bad Bundle: packet table does not match its data")
    starts = (0, *ends[:-1])
    return stamp, group, [(t, ty, data[a:b]) for t, ty, a, b in zip(topics, types, starts, ends)]
