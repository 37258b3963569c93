"""TRANSPORT and ARRIVED (issue #28, beyond the paper): once the swarm has distributed itself, every robot grips
the payload and drives it to the goal beacon. Pure.

Each robot hears two beacons with its range-and-bearing receiver: the payload's CoM and the goal. Their difference is
the way the payload must go, in the robot's own frame (no global position), and it is the same direction for every
robot: each turns to face it and drives, gripping the payload, so the robots pull and push in parallel. With equal
forces, a support centroid on the CoM puts no torque on the payload about it and the payload translates without
turning; the distribution is what makes that so (docs/controller.md, docs/results/transport.md).

The start is decentralized: a robot starts when it has sat in its method's end (DONE or HOLD) for
``transport_settle`` s with every peer it hears announcing an end too, when a peer it trusts announces TRANSPORT
(the start spreads through the swarm at the speed of one hop per tick), or at ``transport_start`` s of sim time
(the methods that never end, REFINE). ``transport_on_ready`` is the baseline without distribution: READY ->
TRANSPORT once the swarm is ready.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..states import State
from .behaviour import Behaviour
from .perception import P, Percept

_ENDS = (State.DONE, State.HOLD)
_MOVING = (State.TRANSPORT, State.ARRIVED)


@dataclass
class TransportParams:
    transport_speed: float = P(0.3, "[m/s] TRANSPORT: forward wheel command (gripped, the wheels are a motor: force "
                                    "max_force x (command - speed) / max_wheel_speed; 0.3 = the wheels' top speed)")
    transport_start: float = P(60.0, "[s] sim time by which every robot that hears a goal starts the transport, "
                                     "whatever its state (the end of distributing for the methods that never end: "
                                     "REFINE); 0 = never by time")
    transport_settle: float = P(3.0, "[s] a robot in its method's end (DONE, HOLD), with every peer it hears "
                                     "announcing an end or TRANSPORT, for this long starts the transport")
    transport_on_ready: bool = P(False, "the baseline without distribution: READY -> TRANSPORT once every robot is "
                                        "ready")
    transport_tolerance: float = P(0.03, "[m] ARRIVED once the goal is this close to the CoM (both beacons); "
                                         "TRANSPORT again beyond twice this")
    transport_turn_first: float = P(0.3, "[rad] a transporting robot facing farther than this from the payload's "
                                         "way turns in place before driving")


class Transport(Behaviour):
    NAME = "transport"
    HANDLERS = {State.TRANSPORT: "on_transport", State.ARRIVED: "on_arrived"}

    def __init__(self, controller):
        super().__init__(controller)
        self._settled_since = None

    def before(self, v: Percept) -> None:
        """Every tick, before the state's handler: whether to start the transport now."""
        c = self.c
        if c.peers.goal is None or c.state in _MOVING or c.state == State.FAILED:
            return
        t, p = v.t, c.p
        peers = c.peers.trusted(t)
        if any(q.data is not None and q.data.state in _MOVING for q in peers.values()) or \
                (p.transport_start > 0 and t >= p.transport_start - 1e-9):
            c.enter(State.TRANSPORT, t)
        elif p.transport_on_ready and c.state == State.READY and c.sync.all_ready(t):
            c.enter(State.TRANSPORT, t)
        elif c.state in _ENDS and all(q.data is not None and q.data.state in _ENDS + _MOVING for q in peers.values()):
            self._settled_since = t if self._settled_since is None else self._settled_since
            if t - self._settled_since >= p.transport_settle - 1e-9:
                c.enter(State.TRANSPORT, t)
        else:
            self._settled_since = None

    def way(self, v: Percept):
        """(direction [rad, base_link], distance [m]) from the CoM to the goal, or None without both beacons."""
        goal, beacon = self.c.peers.goal, v.beacon
        if goal is None or beacon is None:
            return None
        dx = goal.range * math.cos(goal.bearing) - beacon.range * math.cos(beacon.bearing)
        dy = goal.range * math.sin(goal.bearing) - beacon.range * math.sin(beacon.bearing)
        return math.atan2(dy, dx), math.hypot(dx, dy)

    def on_transport(self, v: Percept):
        c, p = self.c, self.c.p
        c.grip = True
        way = self.way(v)
        if way is None:
            return 0.0, 0.0
        heading, dist = way
        if dist < p.transport_tolerance:
            c.enter(State.ARRIVED, v.t)
            return 0.0, 0.0
        if abs(heading) > p.transport_turn_first:
            return c.motion.turn(heading)
        return c.motion.drive(heading, p.transport_speed)

    def on_arrived(self, v: Percept):
        c = self.c
        c.grip = True
        way = self.way(v)
        if way is not None and way[1] > 2 * c.p.transport_tolerance:
            c.enter(State.TRANSPORT, v.t)
        return 0.0, 0.0
