"""ALIGN and APPROACH: find the CoM beacon, face it and drive to the payload, round the robots in the way. Pure."""
from __future__ import annotations

import math
from dataclasses import dataclass

from swarm_core import footbot

from ..states import State
from .behaviour import Behaviour
from .motion import avoid
from .perception import P, Percept, wrap


@dataclass
class ApproachParams:
    approach_speed: float = P(0.10, "[m/s] approach speed")
    search_turn: float = P(1.0, "[rad] heading error used to turn in place while no beacon is heard")
    align_tolerance: float = P(0.2, "[rad] ALIGN ends when the beacon is this close to the front")
    avoid_range: float = P(0.25, "[m] rim-to-rim distance below which a robot ahead pushes an approaching one aside")
    avoid_weight: float = P(2.0, "weight of the push aside at contact (falls off quadratically to avoid_range)")
    avoid_push: float = P(0.5, "share of the push that points away from the robot ahead (the rest goes round it)")
    detour: bool = P(False, "approach: head straight for the beacon (no avoidance at a distance: its push back "
                            "held robots still behind a row); a robot whose way in a touching body (a robot, a "
                            "ghost) blocks goes through a gap wide enough for it, else round the crowd's edge on "
                            "the side with fewer robots heard, until the way in is free (docs/controller.md)")
    detour_gap: float = P(0.03, "[m] detour: a body this close (rim to rim) whose disc lies across the straight way "
                                "in blocks it")
    detour_keep: float = P(0.01, "[m] detour: rim-to-rim gap kept to the body followed")
    detour_hold: float = P(0.0, "[s] detour: the side chosen round a crowd is kept until the way in has been free "
                                "this long (a gap between a crowd's rows does not turn the robot back; 0: chosen "
                                "again at each block; measured both ways in docs/controller.md)")
    detour_reversals: int = P(4, "detour: once the side round a crowd has been reversed this many times on the "
                                 "way in, it is kept until the robot reaches the payload (a robot that turns back "
                                 "at each end of a packed face goes on round it instead; 0: chosen again at each "
                                 "block, always)")


class Approach(Behaviour):
    NAME = "approach"
    HANDLERS = {State.ALIGN: "on_align", State.APPROACH: "on_approach"}

    def __init__(self, controller):
        super().__init__(controller)
        self.detour_side = 0        # ``detour``: +1 round the crowd to the left of the way in, -1 right
        self._free_since = None     # ``detour``: sim time since when the way in has been free (None: blocked)
        self._last_side = 0         # ``detour_reversals``: the side taken last on this way in
        self._reversals = 0         # ``detour_reversals``: how often the side has been reversed on it

    def on_align(self, v: Percept):
        c = self.c
        self._last_side, self._reversals = 0, 0
        if v.beacon is None:
            return c.motion.turn(c.p.search_turn)
        if abs(v.beacon.bearing) < c.p.align_tolerance:
            c.enter(State.APPROACH, v.t)
            return self.approach(v.beacon, v.robots)
        return c.motion.turn(v.beacon.bearing)

    def on_approach(self, v: Percept):
        if v.p_max >= self.c.p.contact_threshold:        # arrival needs the threshold itself (no hysteresis)
            if self._kept():
                self.detour_side = 0     # arrived: a side kept for this way in is not kept for the next
            self._last_side, self._reversals = 0, 0
            self.c.enter(State.READY, v.t)
            return 0.0, 0.0
        return self.approach(v.beacon, v.robots)

    def approach(self, beacon, robots) -> tuple[float, float]:
        """Head for the beacon; a robot (or a ghost) closer than ``avoid_range`` (rim to rim) pushes this one away and
        round it."""
        c, p = self.c, self.c.p
        if beacon is None:
            return c.motion.turn(p.search_turn)
        if p.detour:
            wheels = self._detour(beacon, robots)
            if wheels is not None:
                return wheels
            return c.motion.drive(beacon.bearing, p.approach_speed)   # no push back at a distance
        gx, gy = avoid(math.cos(beacon.bearing), math.sin(beacon.bearing), (*robots, *c.peers.ghost_now),
                       p.avoid_range, p.avoid_weight, p.avoid_push, ahead=beacon.bearing)
        return c.motion.drive(math.atan2(gy, gx), p.approach_speed)

    def _detour(self, beacon, robots) -> tuple[float, float] | None:
        """``detour``: while a body touching this robot (``detour_gap``) lies across the straight way to the beacon,
        go through a gap between two bodies wide enough for it (:func:`gap_in`), else round the crowd with it on
        the inside, steering to keep ``detour_keep`` from it. The side is chosen when the way is first blocked: the
        side of the line to the beacon with fewer of the robots heard; it is kept until the way in has been free
        for ``detour_hold``. None while the way in is free."""
        c, p = self.c, self.c.p
        r2 = 2 * footbot.RADIUS
        near = [r for r in (*robots, *c.peers.ghost_now) if r.range - r2 < p.detour_gap]
        blocking = [r for r in near if r.range * math.cos(r.bearing - beacon.bearing) > 0.0
                    and abs(r.range * math.sin(r.bearing - beacon.bearing)) < r2]
        gap = gap_in(beacon, near) if blocking else None
        if not blocking or gap is not None:  # the way in is free, or a gap between two bodies leads in
            if self._free_since is None:
                self._free_since = c.now
            if c.now - self._free_since >= p.detour_hold - 1e-9 and not self._kept():
                self.detour_side = 0         # free long enough: the next crowd is a new choice
            return None if gap is None else c.motion.drive(gap, p.approach_speed)
        self._free_since = None
        if self.detour_side == 0:       # round the side of the way in with fewer robots heard
            right = sum(math.sin(r.bearing - beacon.bearing) < 0.0 for r in robots)
            self.detour_side = 1 if 2 * right >= len(robots) else -1
            if self._last_side and self.detour_side != self._last_side:
                self._reversals += 1
            self._last_side = self.detour_side
        side = self.detour_side
        travel = beacon.bearing + side * math.pi / 2          # round the beacon, the crowd on the inside
        inside = [r.range - r2 for r in near if abs(wrap(r.bearing - beacon.bearing)) < math.pi / 2]
        bend = max(-p.slide_max_bend, min(p.slide_max_bend, p.slide_gap_gain * (min(inside) - p.detour_keep)))
        heading = travel - side * bend                         # hug the crowd: in if the gap grows, out if it shrinks
        for r in near:                                         # a body in the way round: go round it too
            if abs(wrap(r.bearing - travel)) < p.blocked_angle:
                out = r.bearing + side * math.pi / 2
                if side * wrap(out - heading) > 0.0:
                    heading = out
        heading = wrap(heading)
        if abs(heading) > p.slide_turn_first:
            return c.motion.turn(heading)
        return c.motion.drive(heading, p.approach_speed)

    def _kept(self) -> bool:
        """``detour_reversals``: the side has been reversed often enough on this way in (since ALIGN or the
        last arrival) to be kept until the robot reaches the payload."""
        return 0 < self.c.p.detour_reversals <= self._reversals


def gap_in(beacon, near) -> float | None:
    """The heading (base_link) through a gap between two of the ``near`` bodies (adjacent by bearing) that is
    wide enough for this robot (4R apart, centre to centre) and leads towards the beacon's side, the one closest
    to the beacon's bearing; aimed 2R beyond the gap's middle, so the robot passes through. None: no such gap."""
    r2 = 2 * footbot.RADIUS
    front = sorted(near, key=lambda r: wrap(r.bearing - beacon.bearing))
    best = None
    for a, b in zip(front, front[1:]):
        ax, ay = a.range * math.cos(a.bearing), a.range * math.sin(a.bearing)
        bx, by = b.range * math.cos(b.bearing), b.range * math.sin(b.bearing)
        width = math.hypot(bx - ax, by - ay)
        if width < 2 * r2:
            continue
        nx, ny = (ay - by) / width, (bx - ax) / width          # normal to the pair, pointing away from us
        if nx * (ax + bx) + ny * (ay + by) < 0.0:
            nx, ny = -nx, -ny
        heading = math.atan2((ay + by) / 2 + r2 * ny, (ax + bx) / 2 + r2 * nx)
        if abs(wrap(heading - beacon.bearing)) >= math.pi / 2:
            continue                                         # a gap behind, away from the payload
        if best is None or abs(wrap(heading - beacon.bearing)) < abs(wrap(best - beacon.bearing)):
            best = heading
    return best
