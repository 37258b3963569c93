"""What one tick's sensors say: the controller's input (:class:`Sensors`), the rays that see the payload and the
direction of its surface, and the :class:`Percept` every state handler gets. Pure."""
from __future__ import annotations

import math
from dataclasses import dataclass, field, make_dataclass
from typing import NamedTuple

from swarm_core import footbot
from swarm_core import sensors as sensor_units
from swarm_core.parameters import P
from swarm_core.sensors.range_and_bearing import BEACON, GOAL, Reading

MIN_RANGE = 1e-6          # readings closer than this carry no direction (numerical guard, not a tunable)


# The controller's input: the tick's sim time [s] and one field per sensor unit (swarm_core.sensors.UNITS, in
# their order): proximity (24 ARGoS readings in [0, 1], ray i at footbot.PROXIMITY_ANGLES[i]), rab (this tick's
# range-and-bearing readings), pose ((x, y, yaw) from the positioning sensor, None without it).
Sensors = make_dataclass("Sensors", [("t", float)] + [
    (u.FIELD, object, field(default=u.ABSENT)) if sensor_units.optional(u) else (u.FIELD, object)
    for u in sorted(sensor_units.UNITS, key=sensor_units.optional)])
Sensors.__module__ = __name__
Sensors.__doc__ = "One tick's readings of every sensor unit of the robot (swarm_core.sensors.UNITS), and its time."


@dataclass
class PerceptionParams:
    contact_threshold: float = P(0.5, "proximity reading that counts as touching (0.5 = 2 cm from the rim)")
    contact_release: float = P(0.25, "touching ends below this reading (about 4 cm): hysteresis, so that a robot "
                                     "rounding a corner does not flicker in and out of the others' estimate")
    robot_ray_margin: float = P(0.15, "[rad] a proximity ray this close to a heard robot's disc sees that robot, "
                                      "not the payload")
    robot_ray_reach: float = P(0.03, "[m] beyond 2R + the proximity range, a heard robot masks no ray")


class Percept(NamedTuple):
    """What one tick's sensors say, as the state handlers use it."""
    sensors: Sensors
    beacon: Reading | None        # the CoM beacon's reading, if heard
    robots: list                  # the other robots' readings
    rays: list                    # (angle, reading) of the proximity rays that see the payload
    p_max: float                  # highest of those readings (0 = none)
    surface: float | None         # direction of the payload surface in base_link [rad]
    elapsed: float                # seconds in the current state
    ghosts: tuple = ()            # readings of the remembered silent bodies (``ghosts``), in base_link

    @property
    def t(self) -> float:
        return self.sensors.t


def wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def payload_rays(p: PerceptionParams, proximity, rab) -> list[tuple[float, float]]:
    """(angle, reading) of the rays that see the payload: hits not explained by a nearby robot (RAB)."""
    reach = 2 * footbot.RADIUS + footbot.PROXIMITY_RANGE + p.robot_ray_reach
    robots = [(r.bearing, math.asin(min(1.0, footbot.RADIUS / max(r.range, MIN_RANGE))) + p.robot_ray_margin)
              for r in rab if r.range < reach and r.sender != BEACON and r.sender != GOAL]
    out = []
    pi, tau = math.pi, 2 * math.pi
    for ang, val in zip(footbot.PROXIMITY_ANGLES, proximity):
        if val <= 0.0:
            continue
        for b, half in robots:          # (wrap() inlined: 24 rays x the robots near, every tick)
            if abs((ang - b + pi) % tau - pi) < half:
                break
        else:
            out.append((ang, val))
    return out


def surface_direction(rays) -> float | None:
    """Direction of the payload surface (angle in base_link) from the rays that see it."""
    if not rays:
        return None
    sx = sum(v * v * math.cos(a) for a, v in rays)
    sy = sum(v * v * math.sin(a) for a, v in rays)
    return math.atan2(sy, sx)
