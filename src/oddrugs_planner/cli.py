"""``swarm-plan``: ask the running ``/plan_grasp`` service for a grasp plan and print (or plot) the answer.

examples:
  swarm-plan --shape cross --robots 10 --json               robot centres round the cross (foot-bots, 1 cm gap)
  swarm-plan --shape cross --robots 5 --algorithm exact     the proven optimum
  swarm-plan --payload my_payload.yaml --robots 4 --plot plan.png --spawn
  swarm-plan --reference circle --robots 5 --algorithm oddrugs --seed 3 --json
                                                            the paper's setting: robots on the listed vertices

Exit status: 0 planned; 1 the planner answered that it cannot (the reason is printed); 2 bad arguments; 3 no
planner answered; 130/143 interrupted.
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
from swarm_core.support import CENTROID_METHODS

from . import grasp as grasping
from .problem import ALGORITHMS, DEFAULT_TIME_LIMIT, GRASPS, OBJECTIVES
from .reference import points as reference_points


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="swarm-plan", description="Call /plan_grasp and print the grasp plan.",
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    src = ap.add_mutually_exclusive_group()
    src.add_argument("--shape", choices=tuple(PRESETS), help="payload preset (default cross)")
    src.add_argument("--payload", metavar="FILE", help="payload outline (JSON/YAML: vertices [m], optional com)")
    src.add_argument("--reference", choices=("circle", "box"),
                     help="the OddRuGS reference code's discretization (implies --grasp vertices)")
    ap.add_argument("--grasp", choices=GRASPS, default=None,
                    help="footbot: robot centres round the outline, executable (default); vertices: robots on the "
                         "outline's points themselves (the paper's abstract setting)")
    ap.add_argument("--spacing", type=float, default=None,
                    help="footbot: candidates every SPACING m along the grown outline (default: 128 evenly); "
                         "vertices: points every SPACING m along the outline (default 0.05; 0 = its own vertices)")
    ap.add_argument("--robots", "-n", type=int, default=3, help="number of robots (default 3)")
    ap.add_argument("--radius", type=float, default=grasping.DEFAULT_RADIUS,
                    help=f"footbot grasp: robot radius [m] (default {grasping.DEFAULT_RADIUS:.4f}, the foot-bot)")
    ap.add_argument("--clearance", type=float, default=grasping.DEFAULT_CLEARANCE,
                    help="footbot grasp: rim-to-payload gap, and extra gap between robots [m] (default 0.01)")
    ap.add_argument("--algorithm", choices=ALGORITHMS, default="oddrugs", help="planner (default oddrugs)")
    ap.add_argument("--objective", choices=OBJECTIVES, default="com",
                    help="com: CoM-to-support-centroid distance; load: load-share spread; robust: the worst CoM error "
                         "after losing any one robot (default com)")
    ap.add_argument("--centroid", choices=CENTROID_METHODS, default="points",
                    help="points: mean of the chosen points; hull: mean of their hull vertices, the reference "
                         "code's (default points)")
    ap.add_argument("--steps", type=int, default=0, help="oddrugs step budget (default 1000)")
    ap.add_argument("--stay", type=float, default=float("nan"), help="oddrugs stay probability (default 0.2)")
    ap.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    ap.add_argument("--init", type=int, nargs="*", default=[], help="oddrugs initial candidate indices")
    ap.add_argument("--min-spacing", type=float, default=0.0,
                    help="minimum distance between chosen points [m] (footbot grasp: at least 2 radius + clearance)")
    ap.add_argument("--time-limit", type=float, default=0.0,
                    help=f"solver time limit [s] (default {DEFAULT_TIME_LIMIT:g})")
    ap.add_argument("--com", type=float, nargs=2, metavar=("X", "Y"), help="override the CoM [m]")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--plot", metavar="PNG", help="draw the plan")
    ap.add_argument("--spawn", action="store_true", help="start a planner node for this call if none answers")
    ap.add_argument("--wait", type=float, default=5.0, help="seconds to wait for the service (default 5)")
    return ap


def candidates(opts):
    """(points sent as ``vertices``, CoM, payload outline for the figure)."""
    if opts.reference:
        v = reference_points(opts.reference)
        return v, np.zeros(2), v
    payload = load_payload_file(opts.payload) if opts.payload else preset(opts.shape or "cross")
    if opts.grasp == "footbot":
        return payload.vertices, payload.com, payload.vertices
    spacing = 0.05 if opts.spacing is None else opts.spacing
    v = payload.outline_points(spacing) if spacing > 0 else payload.vertices
    return v, payload.com, payload.vertices


def call(request, wait: float, spawn: bool):
    """Send ``request`` to /plan_grasp; returns (response or None, reason)."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions
    from swarm_msgs.srv import PlanGrasp
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)     # SIGINT/SIGTERM: our handler, one line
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
        res, why = call_service(cli, request, executor, wait=30.0,
                                solve_time=request.time_limit or DEFAULT_TIME_LIMIT)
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
        "positions": [[p.x, p.y] for p in res.positions], "contacts": [[p.x, p.y] for p in res.contacts],
        "cost": _num(res.cost), "com_error": _num(res.com_error),
        "supported": bool(res.supported), "stability_margin": _num(res.stability_margin), "gap": _num(res.gap),
        "lower_bound": _num(res.lower_bound), "proven": bool(res.proven),
        "steps": int(res.steps), "first_supported_step": int(res.first_supported_step),
        "load_shares": [float(s) for s in res.load_shares], "solve_time_s": float(res.solve_time),
        "max_robots": int(res.max_robots), "min_spacing": _num(res.min_spacing),
        "failure_com_error": _num(res.failure_com_error), "failure_margin": _num(res.failure_margin),
        "cost_history": [float(c) for c in res.cost_history],
    }


def _num(x):
    return None if x is None or (isinstance(x, float) and not math.isfinite(x)) else float(x)


def validate(opts):
    if opts.reference:
        if opts.grasp == "footbot":
            raise ValueError("--reference is a list of points: it goes with --grasp vertices")
        opts.grasp = "vertices"
    opts.grasp = opts.grasp or "footbot"
    for name in ("spacing", "min_spacing", "time_limit", "clearance"):
        x = getattr(opts, name)
        if x is not None and not (math.isfinite(x) and x >= 0):
            raise ValueError(f"--{name.replace('_', '-')} must be a non-negative number, got {x}")
    if not (math.isfinite(opts.radius) and opts.radius > 0):
        raise ValueError(f"--radius must be positive, got {opts.radius}")
    if opts.robots < 1:
        raise ValueError(f"--robots must be at least 1, got {opts.robots}")


def main(argv=None) -> int:
    opts = build_parser().parse_args(argv)
    try:
        validate(opts)
        verts, com, outline = candidates(opts)
    except (ValueError, PayloadError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if opts.com:
        com = np.array(opts.com)

    def on_signal(sig, _frame):
        print(f"\n{signal.Signals(sig).name}: stopped", file=sys.stderr)
        sys.exit(128 + sig)
    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    from geometry_msgs.msg import Point
    from swarm_msgs.srv import PlanGrasp
    req = PlanGrasp.Request()
    req.vertices = [Point(x=float(x), y=float(y)) for x, y in verts]
    req.com = Point(x=float(com[0]), y=float(com[1]))
    req.num_robots = opts.robots
    req.algorithm, req.objective, req.centroid = opts.algorithm, opts.objective, opts.centroid
    req.max_steps, req.stay_probability, req.seed = opts.steps, opts.stay, opts.seed
    req.initial_indices = opts.init
    req.min_spacing, req.time_limit = opts.min_spacing, opts.time_limit
    req.grasp, req.robot_radius, req.clearance = opts.grasp, opts.radius, opts.clearance
    req.candidate_spacing = (opts.spacing or 0.0) if opts.grasp == "footbot" else 0.0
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
                  f"supported {d['supported']}, proven {d['proven']}, gap {d['gap']}, {d['steps']} steps, "
                  f"{d['solve_time_s']:.3f} s")
            print(f"  candidates {d['indices']}")
            print(f"  positions {[[round(x, 4), round(y, 4)] for x, y in d['positions']]}")
            print(f"  load shares {[round(s, 4) for s in d['load_shares']]}")
            fe, fm = d["failure_com_error"], d["failure_margin"]
            if fe is not None and fm is not None:
                print(f"  losing any one robot: worst CoM error {fe:.6g} m, worst stability margin {fm:.6g} m"
                      + ("" if fm >= -1e-9 else " (a loss that tips the payload)"))
    if opts.plot and d["success"]:
        from .figure import plot_plan
        plot_plan(opts.plot, outline, com, d["positions"], centroid_method=opts.centroid,
                  contacts=d["contacts"] or None)
        if not opts.json:
            print(f"  plot: {opts.plot}")
    return 0 if d["success"] else 1


if __name__ == "__main__":
    sys.exit(main())
