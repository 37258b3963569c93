"""Asking ``/plan_grasp`` for the grasp slots of a run (the launcher's side of the planned methods)."""
from __future__ import annotations

import numpy as np

from . import slots


class PlanningError(RuntimeError):
    pass


def request_message(f: dict):
    """A ``swarm_msgs/srv/PlanGrasp`` request from :func:`slots.request_fields` (or :func:`slots.replan_fields`)."""
    from geometry_msgs.msg import Point
    from swarm_msgs.srv import PlanGrasp
    return PlanGrasp.Request(vertices=[Point(x=float(x), y=float(y)) for x, y in f["vertices"]],
                             com=Point(x=float(f["com"][0]), y=float(f["com"][1])), num_robots=f["num_robots"],
                             algorithm=f["algorithm"], seed=f["seed"], time_limit=f["time_limit"], grasp=f["grasp"],
                             robot_radius=f["robot_radius"], clearance=f["clearance"], min_spacing=f["min_spacing"])


def plan_slots(node, payload, poses, algorithm: str, seed: int, wait: float):
    """Plan slots for the robots at ``poses`` with the running planner and assign one to each.
    -> (goals, n x 2, row i for robot i; the service response). Raises :class:`PlanningError` with the reason."""
    from rclpy.executors import SingleThreadedExecutor
    from swarm_msgs.srv import PlanGrasp

    from swarm_ros_util import call_service
    f = slots.request_fields(payload, len(poses), algorithm, seed)
    req = request_message(f)
    cli = node.create_client(PlanGrasp, "/plan_grasp")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        res, why = call_service(cli, req, executor, solve_time=f["time_limit"], wait=wait)
    finally:
        executor.remove_node(node)
        node.destroy_client(cli)
    if res is None or not res.success:
        raise PlanningError("the planner did not come up (no /plan_grasp)" if why == "unavailable" else
                            f"planning failed: {res.message if res else why}")
    return slots.assign(poses, np.array([[p.x, p.y] for p in res.positions])), res
