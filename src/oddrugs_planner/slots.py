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
    return _fields(payload.vertices, payload.com, num_robots, algorithm, seed)


def _fields(vertices, com, num_robots: int, algorithm: str, seed: int) -> dict:
    return dict(vertices=np.asarray(vertices, float), com=np.asarray(com, float), num_robots=num_robots,
                algorithm=algorithm, seed=seed, time_limit=TIME_LIMIT, grasp="footbot",
                robot_radius=grasp.DEFAULT_RADIUS, clearance=CLEARANCE, min_spacing=SLOT_SPACING)


def assign(poses: np.ndarray, slots: np.ndarray) -> np.ndarray:
    """One slot per robot, minimising the summed straight-line distance (Hungarian assignment): row i = the goal
    of the robot at ``poses[i]``."""
    slots = np.asarray(slots, float)
    cost = np.hypot(*(np.asarray(poses)[:, None, :2] - slots[None, :, :]).transpose(2, 0, 1))
    rows, cols = linear_sum_assignment(cost)
    goals = np.zeros_like(slots)
    goals[rows] = slots[cols]
    return goals


# ---- re-planning (issue #16): the agents of the planned methods ask again for the robots they still hear ----------
def plan_description(payload: Payload, names, goals, algorithm: str, seed: int) -> dict:
    """What an agent needs to re-plan (its ``plan`` parameter, as JSON): the payload, the request's options and every
    robot's slot in the launch plan."""
    return {"vertices": np.asarray(payload.vertices, float).tolist(), "com": [float(c) for c in payload.com],
            "algorithm": algorithm, "seed": int(seed),
            "goals": {n: [float(g[0]), float(g[1])] for n, g in zip(names, goals)}}


def replan_fields(description: dict, survivors) -> dict:
    """The ``/plan_grasp`` request fields of a re-plan for ``survivors`` (names)."""
    d = description
    return _fields(d["vertices"], d["com"], len(survivors), d["algorithm"], d["seed"])


def reassign(description: dict, survivors, slot_positions) -> dict:
    """The re-plan's assignment, the same in every robot that computes it: the survivors' slots of the launch plan
    matched to the new slots (Hungarian, :func:`assign`). -> {name: (x, y)}. A survivor without a launch slot (a
    foreign robot) is matched from the CoM."""
    names = sorted(survivors)
    start = np.array([description["goals"].get(n, description["com"]) for n in names], float)
    goals = assign(start, np.asarray(slot_positions, float))
    return {n: (float(g[0]), float(g[1])) for n, g in zip(names, goals)}
