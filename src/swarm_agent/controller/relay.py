"""What one agent knows of every robot's place, from its own readings and from what its peers relay (``relay``).

Pure: the controller gives it each tick's readings and pose, and asks it which entries to broadcast
(:meth:`Relay.entries`, wire format in :mod:`swarm_agent.protocol`) and which carriers it cannot hear
(:meth:`Relay.unheard_carriers`). Knowledge carries its age; relayed knowledge is kept only when it is fresher than
what the agent knew, and it can never look fresher than it is (ages are rounded up on the wire and include the
tick the bytes take to arrive), so a silent robot drops out after ``max_age`` instead of being kept alive by the
relay itself.

Lost robots (``declare_lost``, the planned methods' re-plans): silence alone cannot tell a dead robot from one beyond
hearing (a swarm split both ways round a 7 m payload hears nothing of its other half for a minute), so a robot is
lost only when a robot that should hear it does not (:meth:`Relay.witness`), and that declaration is relayed like
news (:meth:`Relay.entries`) and kept: every robot that learns it re-plans without the lost one.
"""
from __future__ import annotations

import math

from swarm_core import run

from .. import protocol


def world_position(pose, r) -> tuple[float, float]:
    """Where the emitter of range-and-bearing reading ``r`` is in the world, seen from ``pose`` (x, y, yaw)."""
    x, y, yaw = pose
    return x + r.range * math.cos(yaw + r.bearing), y + r.range * math.sin(yaw + r.bearing)


class Relay:
    def __init__(self, name: str, max_age: float, declare_lost: bool = False):
        self.name = name
        self.max_age = max_age
        self.declare_lost = declare_lost
        self.known: dict[str, tuple] = {}      # name -> (x, y, contact, sim time it was so)
        self.heard: set[str] = set()           # the peers heard this tick
        self.lost: dict[str, tuple] = {}       # ``declare_lost``: name -> its last known (x, y), declared lost
        self._next = 0                         # where the round robin of broadcast entries goes on

    def update(self, pose, t: float, robots, peers) -> None:
        """This tick's readings (``robots``, with ``peers[name].data`` decoded): what it hears itself (world frame:
        its pose and the reading) replaces what it knew; what its peers relay is kept when fresher."""
        self.heard = {r.sender for r in robots}
        for name in self.heard & self.lost.keys():      # heard again (it joined again): no longer lost
            del self.lost[name]
        if pose is None:
            return
        for r in robots:
            data = peers[r.sender].data
            self.known[r.sender] = (*world_position(pose, r), bool(data and data.contact), t)
            relayed = protocol.decode_relay(bytes(r.data))
            for index, contact, x, y, age in (relayed[1] if relayed else ()):
                name = run.robot_name(index)
                if name == self.name or name in self.heard:
                    continue
                if age == math.inf:
                    if self.declare_lost and name not in self.lost:
                        self._declare(name, (x, y))
                elif name not in self.lost and (name not in self.known or t - age > self.known[name][3]):
                    self.known[name] = (x, y, contact, t - age)

    def witness(self, pose, t: float, last_heard, silent: float, reach: float, speed: float) -> None:
        """``declare_lost``: declare lost every robot it knows of that it should hear and does not: not heard itself
        for ``silent`` s (``last_heard``: name -> the peer's record, with ``heard``, the sim time), although every
        place the robot can have reached since its freshest news (``speed`` times the news' age round where it was)
        lies within ``reach`` of this one. Only a robot that is gone is silent there (the range-and-bearing hears
        every live robot within its range); one merely beyond hearing, or whose news is late, is not declared."""
        if not self.declare_lost or pose is None:
            return
        x0, y0 = pose[0], pose[1]
        for name, (x, y, _contact, since) in list(self.known.items()):
            if name in self.heard or run.robot_index(name) is None:
                continue
            peer = last_heard.get(name)
            if peer is not None and t - peer.heard <= silent:    # (as PeerModel.live counts it)
                continue
            if math.hypot(x - x0, y - y0) + speed * (t - since) <= reach:
                self._declare(name, (x, y))

    def _declare(self, name: str, where) -> None:
        self.lost[name] = where
        self.known.pop(name, None)

    def alive(self, name: str, t: float, within: float) -> bool:
        """Some robot heard ``name`` itself within the last ``within`` seconds."""
        return name in self.known and t - self.known[name][3] <= within

    def entries(self, t: float, period: float) -> list:
        """The next few robots it knows of, round robin: fresh knowledge only, of robots named by the run's
        contract; each with its age when it is read (the bytes reach the next tick's readings, ``period`` on). The
        robots declared lost are in the round too, as lost declarations (age ``math.inf``)."""
        fresh = sorted(n for n, k in self.known.items() if t - k[3] <= self.max_age and run.robot_index(n) is not None)
        fresh += sorted(n for n in self.lost if run.robot_index(n) is not None)
        if not fresh:
            return []
        start = self._next % len(fresh)
        chosen = (fresh[start:] + fresh[:start])[:protocol.RELAY_ENTRIES]
        self._next = start + len(chosen)
        out = []
        for n in chosen:
            if n in self.lost:
                out.append((run.robot_index(n), False, *self.lost[n], math.inf))
                continue
            x, y, contact, since = self.known[n]
            out.append((run.robot_index(n), contact, x, y, t - since + period))
        return out

    def unheard_carriers(self, pose, t: float, excluded) -> list[tuple[float, float]]:
        """The carriers it knows of but does not hear this tick (fresh, not in ``excluded``), in base_link."""
        x0, y0, yaw = pose
        c, s = math.cos(yaw), math.sin(yaw)
        out = []
        for name, (wx, wy, contact, since) in self.known.items():
            if not contact or name in self.heard or name in excluded or t - since > self.max_age:
                continue
            dx, dy = wx - x0, wy - y0
            out.append((c * dx + s * dy, -s * dx + c * dy))
        return out
