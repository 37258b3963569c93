"""How a foot-bot moves, shared by every behaviour: turning, driving, sliding along the payload keeping a gap, and
whether a body is in the way. Pure."""
from __future__ import annotations

import math
from dataclasses import dataclass

from swarm_core import footbot
from swarm_core.sensors.range_and_bearing import Reading

from .perception import P, wrap


@dataclass
class MotionParams:
    turn_gain: float = P(2.0, "[rad/s per rad] heading controller gain")
    turn_max_rate: float = P(1.5, "[rad/s] top turn rate when turning in place")
    drive_max_rate: float = P(2.0, "[rad/s] top turn rate while driving")
    slide_gap: float = P(0.005, "[m] rim-to-payload gap kept while sliding (DISPERSE, STEP, REFINE, READY)")
    slide_gap_gain: float = P(20.0, "[rad/m] heading bend per metre of gap error")
    slide_max_bend: float = P(0.5, "[rad] largest heading bend towards or away from the payload")
    slide_turn_first: float = P(0.7, "[rad] sliding: a larger heading error turns in place first")
    blocked_gap: float = P(0.02, "[m] a robot closer than this (rim to rim) right ahead blocks the way")
    blocked_angle: float = P(math.pi / 3, "[rad] half-width of 'right ahead' for blocked_gap")


def tangent(surface: float, side: int) -> float:
    """Heading (base_link) that moves along the payload: ccw (+1) keeps it on the left, cw (-1) on the right."""
    return wrap(surface - side * math.pi / 2)


def along(surface: float, x: float, y: float) -> float:
    """Component of the vector (x, y) (base_link) along the payload's counter-clockwise tangent."""
    t_ccw = tangent(surface, +1)
    return x * math.cos(t_ccw) + y * math.sin(t_ccw)


def avoid(gx: float, gy: float, robots, rng: float, weight: float, push: float, ahead: float | None = None):
    """The direction (gx, gy) plus, for every robot ahead closer than ``rng`` rim to rim, a push away from it
    and round it (weight falling off quadratically with the gap). "Ahead" is within 90 degrees of ``ahead``
    (base_link), or of the current direction, updated robot by robot, when ``ahead`` is None."""
    for r in robots:
        gap = r.range - 2 * footbot.RADIUS
        if gap >= rng:
            continue
        off = wrap(r.bearing - (math.atan2(gy, gx) if ahead is None else ahead))
        if abs(off) > math.pi / 2:
            continue
        w = weight * ((rng - gap) / rng) ** 2
        slip = r.bearing - math.pi / 2 if off > 0 else r.bearing + math.pi / 2
        gx += w * (push * math.cos(r.bearing + math.pi) + math.cos(slip))
        gy += w * (push * math.sin(r.bearing + math.pi) + math.sin(slip))
    return gx, gy


class Motion:
    """The motion primitives of one controller (its parameters, and its peer model's ghosts as bodies in the way)."""

    def __init__(self, controller):
        self.c = controller

    def turn(self, error: float) -> tuple[float, float]:
        p = self.c.p
        w = max(-p.turn_max_rate, min(p.turn_max_rate, p.turn_gain * error))
        return footbot.twist_to_wheels(0.0, w)

    def drive(self, heading_error: float, speed: float) -> tuple[float, float]:
        p = self.c.p
        w = max(-p.drive_max_rate, min(p.drive_max_rate, p.turn_gain * heading_error))
        v = speed * max(0.0, math.cos(heading_error))
        return footbot.twist_to_wheels(v, w)

    def slide(self, side: int, speed: float, rays, surface) -> tuple[float, float]:
        """Move along the payload in direction ``side`` at ``speed`` m/s, steering to keep ``slide_gap`` from it.

        The heading set-point is the tangent, bent towards the payload when the gap (from the highest proximity
        reading, inverting the sensor model) is too large and away when too small."""
        p = self.c.p
        p_s = max(v for _, v in rays)
        gap = footbot.proximity_distance(p_s) if p_s < 1.0 else 0.0
        bend = max(-p.slide_max_bend, min(p.slide_max_bend, p.slide_gap_gain * (gap - p.slide_gap)))
        err = wrap(tangent(surface, side) + side * bend)
        if abs(err) > p.slide_turn_first:   # facing the wrong way: turn in place first
            return self.turn(err)
        return self.drive(err, speed)

    def blocked(self, robots, heading: float) -> bool:
        """Another robot (or a ghost) right ahead along ``heading``."""
        return any(self.in_the_way(r, heading) for r in (*robots, *self.c.peers.ghost_now))

    def in_the_way(self, r: Reading, heading: float) -> bool:
        """The body read by ``r`` is right ahead along ``heading``: closer than ``blocked_gap`` rim to rim, within
        ``blocked_angle`` of it."""
        p = self.c.p
        return r.range < 2 * footbot.RADIUS + p.blocked_gap and abs(wrap(r.bearing - heading)) < p.blocked_angle
