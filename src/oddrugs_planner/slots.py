"""Grasp slots for the planned methods (``oddrugs``, ``hybrid``): the candidates a foot-bot can stand on, the
request to ``/plan_grasp``, and the assignment of the planned slots to the robots. Pure: no rclpy.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment

from swarm_core import footbot
from swarm_core.payload import Payload

CANDIDATES = 128             # as in the reference code's discretization: finer steps would leave OddRuGS's random
#                              walk too short to spread in 1000 steps
CLEARANCE = 0.002            # [m] rim-to-payload gap of a robot on a candidate
RING_SPACING = 0.005         # [m] sampling of the robot-centre ring before it is thinned to CANDIDATES
SLOT_SPACING = 2 * footbot.RADIUS + 0.01   # [m] chosen slots at least this far apart (two foot-bots and 1 cm)
TIME_LIMIT = 10.0            # [s] solver time limit of the launcher's request


def candidates(payload: Payload, count: int = CANDIDATES) -> np.ndarray:
    """``count`` robot-centre positions round the payload (a foot-bot there touches it, ``CLEARANCE`` away)."""
    full = payload.robot_ring(clearance=CLEARANCE, spacing=RING_SPACING)
    return full[np.round(np.linspace(0, len(full), count, endpoint=False)).astype(int)]


def request_fields(payload: Payload, num_robots: int, algorithm: str, seed: int) -> dict:
    """The fields of the ``/plan_grasp`` request for a swarm of ``num_robots`` foot-bots round ``payload``."""
    return dict(vertices=candidates(payload), com=payload.com, num_robots=num_robots, algorithm=algorithm,
                seed=seed, min_spacing=SLOT_SPACING, time_limit=TIME_LIMIT)


def assign(poses: np.ndarray, slots: np.ndarray) -> np.ndarray:
    """One slot per robot, minimising the summed straight-line distance (Hungarian assignment): row i = the goal
    of the robot at ``poses[i]``."""
    slots = np.asarray(slots, float)
    cost = np.hypot(*(np.asarray(poses)[:, None, :2] - slots[None, :, :]).transpose(2, 0, 1))
    rows, cols = linear_sum_assignment(cost)
    goals = np.zeros_like(slots)
    goals[rows] = slots[cols]
    return goals
