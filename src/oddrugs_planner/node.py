"""ROS 2 node serving ``/plan_grasp`` (swarm_msgs/srv/PlanGrasp): a thin wrapper over :func:`plan.plan`.

Every bad request is answered with ``success=false`` and the reason; the node keeps serving. Requests run on a
multi-threaded executor, so a long solve does not keep other calls waiting. Requests and responses are published on
``/plan_grasp/_service_event`` (ROS 2 service introspection) for recording. Identical requests (the re-planning agents
of one swarm all send the same) are solved once and get the same answer.
"""
from __future__ import annotations

import sys
import threading

import rclpy
from geometry_msgs.msg import Point
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.node import Node
from rclpy.qos import qos_profile_system_default
from rclpy.serialization import serialize_message
from rclpy.service_introspection import ServiceIntrospectionState
from swarm_msgs.srv import PlanGrasp

from swarm_ros_util import ParameterError, declare_table, fail, parameter_help, publish_parameters, run_nodes

from .parameters import table
from .plan import plan

CACHE_SIZE = 64              # answers kept for identical requests


class PlannerNode(Node):
    def __init__(self, **kw):
        super().__init__("oddrugs_planner", **kw)
        p = declare_table(self, table())
        if p["threads"] < 1:
            raise ParameterError(f"parameter 'threads' must be at least 1, got {p['threads']}")
        self.threads = p["threads"]
        self.srv = self.create_service(PlanGrasp, "/plan_grasp", self.on_request,
                                       callback_group=ReentrantCallbackGroup())
        if p["introspection"]:
            self.srv.configure_introspection(self.get_clock(), qos_profile_system_default,
                                             ServiceIntrospectionState.CONTENTS)
        self._params_pub = publish_parameters(self)
        self._cache = {}             # serialized request -> PlanResult: identical requests get one answer
        self._inflight = {}          # serialized request -> Event, while the first of them is solved
        self._lock = threading.Lock()
        self.get_logger().info("serving /plan_grasp")

    def on_request(self, req: PlanGrasp.Request, res: PlanGrasp.Response) -> PlanGrasp.Response:
        try:
            return self._answer(req, res)
        except Exception as exc:  # noqa: BLE001 - a planner bug is answered, never crashes the node
            self.get_logger().error(f"planner error: {exc!r}")
            res.success, res.message = False, f"internal planner error: {exc!r}"
            return res

    def _solve(self, req: PlanGrasp.Request):
        """The plan of ``req``; a request identical to an earlier one (the re-planning agents of one swarm all ask
        the same) gets that one's answer, also while it is still being solved (the last CACHE_SIZE kept)."""
        key = serialize_message(req)
        with self._lock:
            if key in self._cache:
                return self._cache[key]
            event = self._inflight.get(key)
            owner = event is None
            if owner:
                event = self._inflight[key] = threading.Event()
        if not owner:
            event.wait()
            with self._lock:
                if key in self._cache:
                    return self._cache[key]
        try:
            r = self._plan(req)
            with self._lock:
                self._cache[key] = r
                while len(self._cache) > CACHE_SIZE:
                    self._cache.pop(next(iter(self._cache)))
            return r
        finally:
            if owner:
                with self._lock:
                    self._inflight.pop(key, None)
                event.set()

    @staticmethod
    def _plan(req: PlanGrasp.Request):
        return plan([(p.x, p.y) for p in req.vertices], (req.com.x, req.com.y), int(req.num_robots),
                 req.algorithm, req.objective, centroid=req.centroid, max_steps=int(req.max_steps),
                 stay_probability=float(req.stay_probability) if req.stay_probability != 0.0 else float("nan"),
                 seed=int(req.seed), initial_indices=list(req.initial_indices),
                 min_spacing=float(req.min_spacing), time_limit=float(req.time_limit), grasp=req.grasp,
                 robot_radius=float(req.robot_radius), clearance=float(req.clearance),
                    candidate_spacing=float(req.candidate_spacing))

    def _answer(self, req: PlanGrasp.Request, res: PlanGrasp.Response) -> PlanGrasp.Response:
        r = self._solve(req)
        res.success, res.message = r.success, r.message
        res.algorithm, res.objective = r.algorithm, r.objective
        res.indices = r.indices
        res.positions = [Point(x=float(x), y=float(y)) for x, y in r.positions]
        res.contacts = [Point(x=float(x), y=float(y)) for x, y in r.contacts]
        res.cost, res.com_error = r.cost, r.com_error
        res.supported, res.stability_margin = r.supported, r.stability_margin
        res.cost_history = r.cost_history
        res.first_supported_step, res.steps = r.first_supported_step, r.steps
        res.gap, res.lower_bound, res.proven = r.gap, r.lower_bound, r.proven
        res.load_shares, res.solve_time = r.load_shares, r.solve_time_s
        res.max_robots, res.min_spacing = r.max_robots, r.min_spacing
        res.failure_com_error, res.failure_margin = r.failure_com_error, r.failure_margin
        summary = f"{len(req.vertices)} vertices, {req.num_robots} robots, {r.algorithm}/{r.objective}: {r.message}"
        if r.success:
            self.get_logger().info(summary)
        else:
            self.get_logger().warning(f"rejected: {summary}")
        return res


def main(args=None):
    import argparse

    argv = sys.argv if args is None else args
    ap = argparse.ArgumentParser(prog="swarm-planner", description=__doc__.split("\n\n")[0],
                                 epilog=parameter_help(table()), formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    rclpy.init(args=argv)
    try:
        node = PlannerNode()
    except ParameterError as exc:
        rclpy.try_shutdown()
        fail(f"swarm-planner: {exc}")
    executor = rclpy.executors.MultiThreadedExecutor(num_threads=max(2, node.threads))
    sys.exit(run_nodes([node], executor))


if __name__ == "__main__":
    main()
