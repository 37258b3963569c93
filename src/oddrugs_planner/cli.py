"""``swarm-plan``: ask the running ``/plan_grasp`` service for a grasp plan and print (or plot) the answer.

Examples::

    swarm-plan --shape cross --robots 5 --algorithm exact
    swarm-plan --reference circle --robots 5 --algorithm oddrugs --seed 3 --json
    swarm-plan --payload my_payload.yaml --robots 4 --plot plan.png --spawn
"""
from __future__ import annotations

import argparse
import json
import math
import os
import signal
import subprocess
import sys

import numpy as np

from swarm_core.payload import PRESETS, PayloadError, load_payload_file, preset

from .reference import points as reference_points


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="swarm-plan", description="Call /plan_grasp and print the grasp plan.",
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n")[1])
    src = ap.add_mutually_exclusive_group()
    src.add_argument("--shape", choices=PRESETS, help="payload preset (default cross)")
    src.add_argument("--payload", metavar="FILE", help="payload outline (JSON/YAML: vertices [m], optional com)")
    src.add_argument("--reference", choices=("circle", "box"), help="the OddRuGS reference code's discretization")
    ap.add_argument("--spacing", type=float, default=0.05,
                    help="candidate grasp points every SPACING m along the outline (0 = the outline's own vertices)")
    ap.add_argument("--robots", "-n", type=int, default=3)
    ap.add_argument("--algorithm", default="oddrugs", help="oddrugs | exact")
    ap.add_argument("--objective", default="com", help="com | load")
    ap.add_argument("--centroid", default="points", help="points | hull")
    ap.add_argument("--steps", type=int, default=0, help="oddrugs step budget (default 1000)")
    ap.add_argument("--stay", type=float, default=float("nan"), help="oddrugs stay probability (default 0.2)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--init", type=int, nargs="*", default=[], help="oddrugs initial vertex indices")
    ap.add_argument("--min-spacing", type=float, default=0.0, help="minimum distance between chosen points [m]")
    ap.add_argument("--time-limit", type=float, default=0.0, help="exact planner time limit [s]")
    ap.add_argument("--com", type=float, nargs=2, metavar=("X", "Y"), help="override the CoM [m]")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--plot", metavar="PNG", help="draw the plan")
    ap.add_argument("--spawn", action="store_true", help="start a planner node for this call if none answers")
    ap.add_argument("--wait", type=float, default=5.0, help="seconds to wait for the service [s]")
    return ap


def candidates(opts):
    if opts.reference:
        v = reference_points(opts.reference)
        return v, np.zeros(2)
    payload = load_payload_file(opts.payload) if opts.payload else preset(opts.shape or "cross")
    v = payload.outline_points(opts.spacing) if opts.spacing > 0 else payload.vertices
    return v, payload.com


def call(request, wait: float, spawn: bool):
    """Send ``request`` to /plan_grasp; returns (response or None, reason)."""
    import rclpy
    from swarm_msgs.srv import PlanGrasp
    rclpy.init()
    node = rclpy.create_node("swarm_plan_client")
    child = None
    try:
        from swarm_ros_util import call_service
        executor = rclpy.executors.SingleThreadedExecutor()
        executor.add_node(node)
        cli = node.create_client(PlanGrasp, "/plan_grasp")
        if not cli.wait_for_service(timeout_sec=wait):
            if not spawn:
                return None, ("no planner answers on /plan_grasp (ROS_DOMAIN_ID="
                              f"{os.environ.get('ROS_DOMAIN_ID', '0')}). Start one with 'swarm-planner' "
                              "(or pass --spawn to start one for this call).")
            child = subprocess.Popen([sys.executable, "-m", "oddrugs_planner.node"], stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)
        limit = (request.time_limit or 30.0) + 30.0
        res, why = call_service(cli, request, executor, timeout=limit, wait=30.0)
        if res is None:
            return None, ("the planner started with --spawn did not come up within 30 s" if why == "unavailable"
                          else f"the planner did not answer: {why}")
        return res, ""
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        if child is not None:
            child.send_signal(signal.SIGINT)
            try:
                child.wait(10)
            except subprocess.TimeoutExpired:
                child.kill()


def to_dict(res) -> dict:
    return {
        "success": bool(res.success), "message": res.message, "algorithm": res.algorithm,
        "objective": res.objective, "indices": [int(i) for i in res.indices],
        "positions": [[p.x, p.y] for p in res.positions], "cost": _num(res.cost), "com_error": _num(res.com_error),
        "supported": bool(res.supported), "stability_margin": _num(res.stability_margin), "gap": _num(res.gap),
        "steps": int(res.steps), "first_supported_step": int(res.first_supported_step),
        "load_shares": [float(s) for s in res.load_shares], "solve_time_s": float(res.solve_time),
        "cost_history": [float(c) for c in res.cost_history],
    }


def _num(x):
    return None if x is None or (isinstance(x, float) and math.isnan(x)) else float(x)


def main(argv=None) -> int:
    opts = build_parser().parse_args(argv)
    try:
        verts, com = candidates(opts)
    except PayloadError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if opts.com:
        com = np.array(opts.com)
    from geometry_msgs.msg import Point
    from swarm_msgs.srv import PlanGrasp
    req = PlanGrasp.Request()
    req.vertices = [Point(x=float(x), y=float(y)) for x, y in verts]
    req.com = Point(x=float(com[0]), y=float(com[1]))
    if opts.robots < 0:
        print(f"error: --robots must not be negative, got {opts.robots}", file=sys.stderr)
        return 2
    req.num_robots = opts.robots
    req.algorithm, req.objective, req.centroid = opts.algorithm, opts.objective, opts.centroid
    req.max_steps, req.stay_probability, req.seed = opts.steps, opts.stay, opts.seed
    req.initial_indices = opts.init
    req.min_spacing, req.time_limit = opts.min_spacing, opts.time_limit
    res, reason = call(req, opts.wait, opts.spawn)
    if res is None:
        print(f"error: {reason}", file=sys.stderr)
        return 3
    d = to_dict(res)
    if opts.json:
        print(json.dumps(d))
    else:
        print(f"{'OK' if d['success'] else 'FAILED'}: {d['message']}")
        if d["success"]:
            print(f"  {d['algorithm']}/{d['objective']}: cost {d['cost']:.6g}, CoM error {d['com_error']:.6g} m, "
                  f"supported {d['supported']}, gap {d['gap']}, {d['steps']} steps, {d['solve_time_s']:.3f} s")
            print(f"  vertices {d['indices']}")
            print(f"  load shares {[round(s, 4) for s in d['load_shares']]}")
    if opts.plot and d["success"]:
        from .figure import plot_plan
        plot_plan(opts.plot, verts, com, d["indices"], centroid_method=opts.centroid)
        if not opts.json:
            print(f"  plot: {opts.plot}")
    return 0 if d["success"] else 1


if __name__ == "__main__":
    sys.exit(main())
