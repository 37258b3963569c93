"""READY: in contact, broadcast "ready" and wait for the swarm (the paper's synchronisation), making room for the
robots still on their way. Pure."""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..states import State
from .behaviour import Behaviour
from .dispersion import away_from
from .motion import tangent
from .perception import P, Percept


@dataclass
class ReadyParams:
    num_robots: int = P(0, "robots to wait for in READY (0 = every robot heard)")
    ready_timeout: float = P(30.0, "[s] longest wait in READY (a robot that cannot reach the payload must not block)")
    make_room_speed: float = P(0.05, "[m/s] top speed of READY robots making room for peers not yet ready (0: they "
                                     "wait still; the step's default, as in the paper)")


class Ready(Behaviour):
    NAME = "sync"
    HANDLERS = {State.READY: "on_ready"}

    def on_ready(self, v: Percept):
        c = self.c
        if self.all_ready(v.t):
            c.enter(State.REFINE if c.p.hold_then_refine else State.DISPERSE, v.t)
            return 0.0, 0.0
        return self._make_room(v.robots, v.rays, v.surface, v.t)

    def all_ready(self, t: float) -> bool:
        """Every live peer has reached READY in this cycle (or is past it) and the swarm is complete; or we have
        waited ``ready_timeout`` (a robot that cannot reach the payload must not block the others forever)."""
        c = self.c
        if t - c.ready_since >= c.p.ready_timeout:
            return True
        peers = c.peers.live(t)
        for name, peer in peers.items():
            d = peer.data
            if name in c.peers.distrusted:
                continue
            if d is None:
                return False
            if not (d.cycle > c.cycle or (d.cycle == c.cycle and d.ready)):
                return False
        gone = len(c.peers.last_heard) - len(peers)          # heard once, silent since: no longer waited for
        return c.p.num_robots <= 0 or len(peers) + 1 >= c.p.num_robots - gone

    def _make_room(self, robots, rays, surface, t) -> tuple[float, float]:
        """READY holds contact; while some live peer is still not ready (often blocked behind a row of ready robots
        in a cluster start), ready robots slide slowly along the repulsion so the row opens up for it."""
        c = self.c
        if surface is None or c.p.goal or c.p.make_room_speed <= 0:
            return 0.0, 0.0
        waiting = any(p.data is not None and p.data.cycle == c.cycle and not p.data.ready
                      for p in c.peers.live(t).values())
        if not waiting:
            return 0.0, 0.0
        side, force = away_from(c.p, robots, surface)
        if not side or c.motion.blocked(robots, tangent(surface, side)):
            return 0.0, 0.0
        return c.motion.slide(side, c.p.make_room_speed * math.tanh(force / c.p.force_scale), rays, surface)
