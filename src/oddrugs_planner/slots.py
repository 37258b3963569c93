"""Grasp slots for the planned methods (``oddrugs``, ``hybrid``): the request to ``/plan_grasp`` for a swarm of
foot-bots, and the assignment of the planned slots to the robots. Pure: no rclpy. The candidates themselves are the
planner's (:mod:`oddrugs_planner.grasp`): the launcher, ``swarm-plan`` and the service share one code path.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment

from swarm_core.payload import Payload

from . import grasp

TIME_LIMIT = 10.0            # [s] solver time limit of the launcher's request
# the planned methods' robots drive to their slots with the positioning sensor and then hold contact there: a slot
# 2 mm off the payload (the rim inside the proximity sensor's full-reading range), slots 2R + 1 cm apart
CLEARANCE = 0.002
SLOT_SPACING = 2 * grasp.DEFAULT_RADIUS + 0.01


def request_fields(payload: Payload, num_robots: int, algorithm: str, seed: int) -> dict:
    """The fields of the ``/plan_grasp`` request for a swarm of ``num_robots`` foot-bots round ``payload``: the
    service's foot-bot grasp (128 candidates round the grown outline), with the slots ``CLEARANCE`` off the payload
    and ``SLOT_SPACING`` apart."""
    return dict(vertices=payload.vertices, com=payload.com, num_robots=num_robots, algorithm=algorithm, seed=seed,
                time_limit=TIME_LIMIT, grasp="footbot", robot_radius=grasp.DEFAULT_RADIUS, clearance=CLEARANCE,
                min_spacing=SLOT_SPACING)


def assign(poses: np.ndarray, slots: np.ndarray) -> np.ndarray:
    """One slot per robot, minimising the summed straight-line distance (Hungarian assignment): row i = the goal
    of the robot at ``poses[i]``."""
    slots = np.asarray(slots, float)
    cost = np.hypot(*(np.asarray(poses)[:, None, :2] - slots[None, :, :]).transpose(2, 0, 1))
    rows, cols = linear_sum_assignment(cost)
    goals = np.zeros_like(slots)
    goals[rows] = slots[cols]
    return goals
