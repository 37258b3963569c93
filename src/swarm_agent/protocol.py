"""The bytes each agent broadcasts through its range-and-bearing actuator (4 bytes, up to 57 with a relay).

``[0x53, state, cycle & 0xff, flags]`` with flags bit 0 = ready in this cycle, bit 1 = touching the payload, bits 2
and 3 = blocked by a neighbour while it wants to slide counter-clockwise (bit 2) or clockwise (bit 3) along the payload
(REFINE, ``refine_push``: the neighbour ahead makes way), bit 4 = out of reach of the payload with a neighbour in
the way in (REFINE: the neighbours make room, ``refine_room``), bit 5 = the push of bits 2-3 makes room for such a
robot (it goes before the gradient).
Other robots read them from their RAB readings: this is how "ready" reaches every agent deterministically in lockstep.

With ``relay`` (swarm_agent.controller) a relay section follows: ``0x52``, the sender's own world position (two
float32, m), then up to :data:`RELAY_ENTRIES` robots it knows of, each ``uint16 index | contact << 15``, two float32
(world x, y [m]) and the age of that knowledge (uint8, tenths of a second, at most 25.4 s): how a robot learns where
the carriers are that it cannot hear (the range-and-bearing reaches 3 m; a 2.8 m payload's far side is beyond it).
An entry whose age byte is :data:`LOST_AGE` (255) says instead that the robot was declared lost (a robot that should
have heard it did not; swarm_agent.controller.relay): the planned methods re-plan without it.
"""
from __future__ import annotations

import functools
import math
import struct
from dataclasses import dataclass
from functools import lru_cache

MAGIC = 0x53
READY_FLAG = 1
CONTACT_FLAG = 2
PUSH_CCW_FLAG = 4
PUSH_CW_FLAG = 8
ROOM_FLAG = 16
PUSH_FOR_ROOM_FLAG = 32
RELAY = 0x52
RELAY_ENTRIES = 4              # 4 + 1 + 8 + 4 x 11 = 57 bytes of the foot-bot's 64
LOST_AGE = 255                 # the age byte of a lost declaration (ages go up to 254: 25.4 s)
_OWN = struct.Struct("<ff")
_ENTRY = struct.Struct("<HffB")


@dataclass(frozen=True)
class PeerData:
    state: int
    cycle: int
    ready: bool
    contact: bool
    push: int = 0      # +1 / -1: blocked while it wants to slide ccw / cw along the payload; 0: not pushing
    room: bool = False  # out of reach of the payload, a neighbour in the way in: asks for room
    for_room: bool = False  # the push makes room for such a robot


def encode(state: int, cycle: int, ready: bool, contact: bool, push: int = 0, room: bool = False,
           for_room: bool = False) -> bytes:
    flags = (READY_FLAG if ready else 0) | (CONTACT_FLAG if contact else 0) | \
        (PUSH_CCW_FLAG if push > 0 else PUSH_CW_FLAG if push < 0 else 0) | (ROOM_FLAG if room else 0) | \
        (PUSH_FOR_ROOM_FLAG if push and for_room else 0)
    return bytes([MAGIC, state & 0xFF, cycle & 0xFF, flags])


@lru_cache(maxsize=4096)   # a swarm broadcasts few distinct announcements; every agent decodes each one per tick
def decode(data: bytes) -> PeerData | None:
    """The peer's announcement, or None for bytes that are not ours (an empty or foreign payload)."""
    if len(data) < 4 or data[0] != MAGIC:
        return None
    f = data[3]
    push = 1 if f & PUSH_CCW_FLAG else -1 if f & PUSH_CW_FLAG else 0
    return PeerData(state=data[1], cycle=data[2], ready=bool(f & READY_FLAG), contact=bool(f & CONTACT_FLAG), push=push,
                    room=bool(f & ROOM_FLAG), for_room=bool(push and f & PUSH_FOR_ROOM_FLAG))


@functools.lru_cache(maxsize=4096)
def decode_cached(data: bytes) -> PeerData | None:
    """:func:`decode` of the first 4 bytes of a broadcast, remembered (PeerData is immutable, and a swarm's
    announcements repeat tick after tick: n² decodes per tick otherwise)."""
    return decode(data)


def encode_relay(own: tuple[float, float], entries) -> bytes:
    """The relay section: ``own`` (x, y) and ``entries`` of (index, contact, x, y, age [s]), at most
    :data:`RELAY_ENTRIES` (indices above 32767 and non-finite positions are left out). An age of ``math.inf`` is a
    lost declaration (:data:`LOST_AGE`)."""
    out = bytearray([RELAY]) + _OWN.pack(*own)
    for index, contact, x, y, age in list(entries)[:RELAY_ENTRIES]:
        if 0 <= index < 0x8000 and math.isfinite(x) and math.isfinite(y):
            # rounded up: relayed knowledge must never look fresher than it is (it would never age, hop by hop)
            tenths = LOST_AGE if age == math.inf else min(LOST_AGE - 1, max(0, math.ceil(age * 10 - 1e-9)))
            out += _ENTRY.pack(index | (0x8000 if contact else 0), x, y, tenths)
    return bytes(out)


@lru_cache(maxsize=4096)   # one sender's bytes reach every robot in its range
def decode_relay(data: bytes):
    """-> (own (x, y), ((index, contact, x, y, age [s]), ...)) from a full broadcast, or None without a relay; the
    age of a lost declaration is ``math.inf``."""
    if len(data) < 13 or data[4] != RELAY:
        return None
    own = _OWN.unpack_from(data, 5)
    entries = []
    for off in range(13, len(data) - _ENTRY.size + 1, _ENTRY.size):
        word, x, y, age = _ENTRY.unpack_from(data, off)
        entries.append((word & 0x7FFF, bool(word & 0x8000), x, y, math.inf if age == LOST_AGE else age / 10))
    return own, tuple(entries)
