"""WALL_FOLLOW: the paper's Eq. 2 for t_f, between two dispersions. Pure.

Eq. 2 (ARGoS cm/s): outer wheel ``v_o``, inner wheel ``v_i = c_t * (p_s - o) + 1``; the inside is the side with the
larger summed proximity, ``p_s`` the highest reading.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from swarm_core.units import cm_s_to_m_s

from ..states import State
from .behaviour import Behaviour
from .perception import P, Percept, wrap


@dataclass
class WallFollowParams:
    outer_speed_cm_s: float = P(3.0, "Eq. 2 v_o [cm/s] (paper: 3 cm/s)")
    inner_base_cm_s: float = P(1.0, "the '+1' of Eq. 2 [cm/s]")
    turning_coefficient: float = P(15.0, "Eq. 2 c_t [cm/s per unit of reading]")
    offset: float = P(0.7, "Eq. 2 o, desired highest reading (0.7 = 1.4 cm from the payload)")
    wall_follow_time: float = P(3.0, "t_f [s]")


def wall_follow_wheels(inside_left: bool, p_s: float, outer_cm_s: float, inner_base_cm_s: float, c_t: float,
                       offset: float, scale: float = 1.0) -> tuple[float, float]:
    """Eq. 2: outer wheel v_o, inner wheel c_t * (p_s - o) + 1 (cm/s), both scaled by ``scale``; -> (left, right) m/s."""
    outer = cm_s_to_m_s(outer_cm_s) * scale
    inner = cm_s_to_m_s(c_t * (p_s - offset) + inner_base_cm_s) * scale
    return (inner, outer) if inside_left else (outer, inner)


class WallFollow(Behaviour):
    NAME = "wall_follow"
    HANDLERS = {State.WALL_FOLLOW: "on_wall_follow"}

    def on_wall_follow(self, v: Percept):
        c = self.c
        if v.elapsed >= c.p.wall_follow_time:
            c.enter(State.STEP, v.t)       # the dispersion's own STEP from its first tick (no slide in the step)
            return c.handler(State.STEP)(v._replace(elapsed=0.0))
        return self.wall_follow(v.rays, v.beacon)

    def wall_follow(self, rays, beacon) -> tuple[float, float]:
        """Eq. 2 as the paper states it: the inside is the side with the larger summed proximity."""
        c, p = self.c, self.c.p
        if not rays:
            return c.approach.approach(beacon, [])
        left = sum(v for a, v in rays if 0 < wrap(a) < math.pi)
        right = sum(v for a, v in rays if wrap(a) < 0)
        inside_left = left >= right
        if c.side == 0:
            c.side = 1 if inside_left else -1
        p_s = max(v for _, v in rays)
        return wall_follow_wheels(inside_left, p_s, p.outer_speed_cm_s, p.inner_base_cm_s, p.turning_coefficient,
                                  p.offset)
