"""What must hold in any run, whatever the payload, swarm or controller (pure: no rclpy).

Used by the simulator (a loud warning and a ``payload_moved`` event while the run goes), the bag summary, the
offline runner and the generated user cases of the tests.
"""
from __future__ import annotations

import math

import numpy as np

from . import support

# Before transport nothing should move the payload: the robots only touch it, and its ground friction bound is above
# what the swarm's motors can push (:func:`friction_force_for`). A move beyond this is a physics or set-up error.
DRIFT_LIMIT = 0.03           # [m] largest CoM displacement from tick 0 that is not flagged
DRIFT_ANGLE_LIMIT = 0.05     # [rad] largest payload rotation from tick 0 that is not flagged


def drift(pose0, pose1, com_local) -> tuple[float, float]:
    """(CoM displacement [m], rotation [rad]) of the payload between two poses (x, y, yaw) of its frame, for its CoM
    at ``com_local`` in the payload frame."""
    def com_world(p):
        c, s = math.cos(p[2]), math.sin(p[2])
        return np.array([p[0] + c * com_local[0] - s * com_local[1], p[1] + s * com_local[0] + c * com_local[1]])
    return float(np.hypot(*(com_world(pose1) - com_world(pose0)))), rotation(pose0[2], pose1[2])


def rotation(yaw0: float, yaw1: float) -> float:
    """How far [rad] a heading turned from ``yaw0`` to ``yaw1`` (the shorter way)."""
    return float(abs(math.atan2(math.sin(yaw1 - yaw0), math.cos(yaw1 - yaw0))))


def drift_exceeded(displacement: float, rotation: float) -> bool:
    return displacement > DRIFT_LIMIT or rotation > DRIFT_ANGLE_LIMIT


def live_com_error(live_positions, com) -> float:
    """The CoM error over every live robot, touching the payload or not (NaN with none): equal to the carriers'
    CoM error exactly when every live robot carries; a live robot that does not carry makes it larger."""
    pts = np.asarray(live_positions, float).reshape(-1, 2)
    return support.com_error(pts, com) if len(pts) else float("nan")


def live_viable(live_positions, com) -> bool:
    """The paper's viability: the CoM lies in the convex hull of every live robot's position, touching or not."""
    pts = np.asarray(live_positions, float).reshape(-1, 2)
    return support.is_viable(pts, com) if len(pts) else False
