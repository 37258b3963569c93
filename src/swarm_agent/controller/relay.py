"""What one agent knows of every robot's place, from its own readings and from what its peers relay (``relay``).

Pure: the controller gives it each tick's readings and pose, and asks it which entries to broadcast
(:meth:`Relay.entries`, wire format in :mod:`swarm_agent.protocol`) and which carriers it cannot hear
(:meth:`Relay.unheard_carriers`). Knowledge carries its age; relayed knowledge is kept only when it is fresher than
what the agent knew, and it can never look fresher than it is (ages are rounded up on the wire and include the
tick the bytes take to arrive), so a silent robot drops out after ``max_age`` instead of being kept alive by the
relay itself.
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
    def __init__(self, name: str, max_age: float):
        self.name = name
        self.max_age = max_age
        self.known: dict[str, tuple] = {}      # name -> (x, y, contact, sim time it was so)
        self.heard: set[str] = set()           # the peers heard this tick
        self._next = 0                         # where the round robin of broadcast entries goes on

    def update(self, pose, t: float, robots, peers) -> None:
        """This tick's readings (``robots``, with ``peers[name].data`` decoded): what it hears itself (world frame:
        its pose and the reading) replaces what it knew; what its peers relay is kept when fresher."""
        self.heard = {r.sender for r in robots}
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
                if name not in self.known or t - age > self.known[name][3]:
                    self.known[name] = (x, y, contact, t - age)

    def alive(self, name: str, t: float, within: float) -> bool:
        """Some robot heard ``name`` itself within the last ``within`` seconds."""
        return name in self.known and t - self.known[name][3] <= within

    def news_window(self, within: float, t: float, period: float) -> float:
        """How old a live robot's news may be when it reaches this one: ``within`` (relay_age) and one turn of the
        round robin. News is relayed while it is younger than ``max_age``, and each robot relays a given robot once
        per turn (ceil(robots it knows / RELAY_ENTRIES) ticks), so the last hop can add a whole turn: 2 s at 80
        robots, where relay_age alone called live robots lost (23 re-plan requests in one fault-free run on the L).
        At 10 robots a turn is 0.3 s."""
        known = sum(1 for k in self.known.values() if t - k[3] <= self.max_age)
        return within + math.ceil(known / protocol.RELAY_ENTRIES) * period

    def entries(self, t: float, period: float) -> list:
        """The next few robots it knows of, round robin: fresh knowledge only, of robots named by the run's
        contract; each with its age when it is read (the bytes reach the next tick's readings, ``period`` on)."""
        fresh = sorted(n for n, k in self.known.items() if t - k[3] <= self.max_age and run.robot_index(n) is not None)
        if not fresh:
            return []
        start = self._next % len(fresh)
        chosen = (fresh[start:] + fresh[:start])[:protocol.RELAY_ENTRIES]
        self._next = start + len(chosen)
        out = []
        for n in chosen:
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
