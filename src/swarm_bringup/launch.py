"""``swarm-launch``: start the whole graph (simulator, agents, planner, recorder), show progress, summarise the run
from its bag, and stop everything cleanly.

Each node runs in an OS process of its own (agents: ``--agents-per-process``), on one ROS_DOMAIN_ID with
localhost-only discovery by default. Exit status: 0 the run finished viable; 1 it finished not viable; 2 bad
arguments; 3 a node failed to start or the simulator died; 130/143 interrupted by SIGINT/SIGTERM (the bag is still
finalized).

The launcher's parts: :mod:`.composition` (which nodes, with which parameters), :mod:`.supervisor` (the processes),
:mod:`.live` (progress and summary); planning is :mod:`oddrugs_planner.client`.
"""
from __future__ import annotations

import argparse
import os
import signal
import sys
import time
from pathlib import Path

from oddrugs_planner.client import PlanningError
from swarm_agent import methods
from swarm_core.payload import PRESETS, PayloadError, load_payload_file, preset
from swarm_sim.placement import PLACEMENTS, PlacementError, initial_poses

from . import composition, live
from .config import ConfigFileError, resolve_params
from .supervisor import Supervisor


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="swarm-launch", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    src = ap.add_mutually_exclusive_group()
    src.add_argument("--shape", choices=PRESETS, default="cross", help="payload preset")
    src.add_argument("--payload", metavar="FILE", help="payload outline file (JSON/YAML, metres)")
    ap.add_argument("--robots", "-n", type=int, default=10)
    ap.add_argument("--method", choices=methods.NAMES, default="potential")
    ap.add_argument("--placement", choices=PLACEMENTS, default="cluster")
    ap.add_argument("--duration", type=float, default=60.0, help="simulated seconds")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--mode", choices=("lockstep", "realtime"), default="lockstep")
    ap.add_argument("--rate-factor", type=float, default=1.0, help="realtime mode: sim seconds per wall second")
    ap.add_argument("--params", metavar="FILE.yaml",
                    help="ROS parameters for any node (ros__parameters YAML): a path, or the name of an installed "
                         "file (agent, sim, noisy)")
    ap.add_argument("--record", metavar="PATH.mcap", help="bag path (default: run.mcap in a timestamped run folder)")
    ap.add_argument("--no-record", action="store_true", help="do not record a bag")
    ap.add_argument("--runs-dir", type=Path, default=Path("runs"), help="where the run folders go")
    ap.add_argument("--domain-id", type=int, help="ROS_DOMAIN_ID (default: $ROS_DOMAIN_ID, else one from the pid)")
    ap.add_argument("--discovery", choices=("LOCALHOST", "SUBNET"), default="LOCALHOST",
                    help="ROS_AUTOMATIC_DISCOVERY_RANGE for every node")
    ap.add_argument("--agents-per-process", type=int, default=1, help="agent nodes per OS process (past ~50 robots)")
    ap.add_argument("--executor", choices=("single", "events"), default="events", help="rclpy executor of sim/agents")
    ap.add_argument("--planner-algorithm", choices=("oddrugs", "exact"), default="oddrugs",
                    help="oddrugs/hybrid methods: the planner that places the robots")
    ap.add_argument("--wait-subscribers", type=int, default=0, metavar="N",
                    help="before the first tick, wait for N more readers of /swarm/state (a visualiser, a test)")
    ap.add_argument("--plot", action="store_true", help="also write the run's figure next to the bag")
    ap.add_argument("--quiet", action="store_true", help="no live progress line")
    ap.add_argument("--startup-timeout", type=float, default=60.0, help="wall seconds for the graph to come up")
    return ap


def run_paths(opts) -> tuple[Path, Path | None, Path]:
    """(run folder, bag or None, logs folder)."""
    if opts.record:
        bag = Path(opts.record)
        return bag.with_suffix(""), bag, Path(str(bag.with_suffix("")) + ".logs")
    stamp = time.strftime("%Y%m%d-%H%M%S")
    d = opts.runs_dir / f"{stamp}-{opts.shape if not opts.payload else Path(opts.payload).stem}-{opts.method}" \
                        f"-n{opts.robots}-s{opts.seed}"
    return d, (None if opts.no_record else d / "run.mcap"), d / "logs"


class Launcher:
    def __init__(self, opts):
        self.o = opts
        self.stop_signal = None
        self.run_dir, self.bag, self.logs = run_paths(opts)
        env = dict(os.environ)
        dom = opts.domain_id if opts.domain_id is not None else \
            int(os.environ["ROS_DOMAIN_ID"]) if os.environ.get("ROS_DOMAIN_ID", "").isdigit() else os.getpid() % 100 + 1
        self.domain = dom
        env.update(ROS_DOMAIN_ID=str(dom), ROS_AUTOMATIC_DISCOVERY_RANGE=opts.discovery, PYTHONUNBUFFERED="1")
        env.pop("ROS_LOCALHOST_ONLY", None)
        self.env = env
        self.names = [f"fb{i}" for i in range(opts.robots)]
        self.params_file = self.logs / "params.yaml"
        user = [opts.params] if opts.params else []
        self.sup = Supervisor(self.logs, env, [self.params_file, *user])
        self.live = None

    def run(self) -> int:
        o = self.o
        payload = load_payload_file(o.payload) if o.payload else preset(o.shape)
        poses = initial_poses(payload, o.robots, o.placement, o.seed)
        method = methods.get(o.method)
        recording = self.bag is not None
        params = composition.parameters(o, self.names, payload, poses, None, recording, composition.run_metadata(o))
        composition.write_parameters(params, self.params_file)
        if recording:
            self.bag.parent.mkdir(parents=True, exist_ok=True)
            self.sup.spawn("recorder", "swarm_bringup.recorder", [str(self.bag)])
        print(f"run folder {self.run_dir} (ROS_DOMAIN_ID={self.domain}, {o.discovery.lower()} discovery)")
        import rclpy
        from rclpy.signals import SignalHandlerOptions
        # the launcher's own node (progress, planning client) joins the run's graph, not the shell's
        os.environ.update({k: self.env[k] for k in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE")})
        # the launcher handles SIGINT/SIGTERM itself (stop the children in order, finalize the bag)
        rclpy.init(domain_id=self.domain, signal_handler_options=SignalHandlerOptions.NO)
        node = rclpy.create_node("swarm_launch")
        try:
            self.sup.spawn("planner", "oddrugs_planner.node", essential=False)
            if method.needs_plan:
                from oddrugs_planner.client import plan_slots
                goals, res = plan_slots(node, payload, poses, o.planner_algorithm, o.seed, wait=o.startup_timeout)
                print(f"plan ({res.algorithm}): CoM error {res.com_error * 100:.2f} cm, supported {res.supported}, "
                      f"{res.message}")
                params = composition.parameters(o, self.names, payload, poses, goals, recording,
                                                composition.run_metadata(o))
                composition.write_parameters(params, self.params_file)
            # the simulator before the agents: in LOCALHOST discovery only the first 32 participants on the machine
            # are announced to, and every agent must find the simulator (agents need not find each other); with
            # 50 agent processes started first, the simulator could come 51st and some agents never found it
            self.sim = self.sup.spawn("sim", "swarm_sim.node")
            for p in composition.agent_groups(self.names, o.agents_per_process):
                self.sup.spawn(p.name, p.module, p.args + ["--executor", o.executor], p.ros_args, p.essential)
            code, self.live = live.watch(node, self.sup, self.sim, o, lambda: self.stop_signal)
            return code
        finally:
            node.destroy_node()
            rclpy.try_shutdown()

    def finish(self, code: int) -> int:
        # agents and planner first, the recorder last so it sees the end of the run
        self.sup.stop([c.name for c in self.sup.children if c.name != "recorder"])
        time.sleep(0.3)
        self.sup.stop(["recorder"], timeout=15.0)
        return live.report(code, self.live, self.bag, self.o)


def validate(opts):
    """Bad arguments: one line naming the problem (exit 2)."""
    if opts.robots < 1:
        raise ValueError(f"--robots must be at least 1, got {opts.robots}")
    if opts.duration <= 0:
        raise ValueError(f"--duration must be positive, got {opts.duration}")
    if opts.domain_id is not None and not 0 <= opts.domain_id <= 101:
        raise ValueError(f"--domain-id must be in 0..101, got {opts.domain_id}")
    if opts.params:
        opts.params = str(resolve_params(opts.params))
    if opts.payload:
        load_payload_file(opts.payload)


def main(argv=None) -> int:
    opts = build_parser().parse_args(argv)
    try:
        validate(opts)
    except (ValueError, PayloadError, ConfigFileError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    la = Launcher(opts)

    def on_signal(sig, _frame):
        la.stop_signal = sig
    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    code = 3
    try:
        code = la.run()
    except PlacementError as exc:
        print(f"error: {exc}", file=sys.stderr)
        code = 2
    except PlanningError as exc:          # planning failed, the planner did not come up
        print(f"error: {exc}")
        code = 3
    finally:
        code = la.finish(code)
    return code


if __name__ == "__main__":
    sys.exit(main())
