"""The bytes each agent broadcasts through its range-and-bearing actuator (4 bytes).

``[0x53, state, cycle & 0xff, flags]`` with flags bit 0 = ready in this cycle, bit 1 = touching the payload.
Other robots read them from their RAB readings: this is how "ready" reaches every agent deterministically in lockstep.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

MAGIC = 0x53
READY_FLAG = 1
CONTACT_FLAG = 2


@dataclass(frozen=True)
class PeerData:
    state: int
    cycle: int
    ready: bool
    contact: bool


def encode(state: int, cycle: int, ready: bool, contact: bool) -> bytes:
    return bytes([MAGIC, state & 0xFF, cycle & 0xFF, (READY_FLAG if ready else 0) | (CONTACT_FLAG if contact else 0)])


@lru_cache(maxsize=4096)   # a swarm broadcasts few distinct announcements; every agent decodes each one per tick
def decode(data: bytes) -> PeerData | None:
    """The peer's announcement, or None for bytes that are not ours (an empty or foreign payload)."""
    if len(data) < 4 or data[0] != MAGIC:
        return None
    return PeerData(state=data[1], cycle=data[2], ready=bool(data[3] & READY_FLAG), contact=bool(data[3] & CONTACT_FLAG))
