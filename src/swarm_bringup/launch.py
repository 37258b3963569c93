"""``swarm-launch``: start the whole graph (simulator, one agent process per robot, planner, recorder), show
progress, summarise the run from its bag, and stop everything cleanly.

Each node is a separate OS process on sim time, on one ROS_DOMAIN_ID with localhost-only discovery by default.
Exit status: 0 the run finished viable; 1 it finished not viable; 2 bad arguments; 3 a node failed to start or the
simulator died; 130/143 interrupted by SIGINT/SIGTERM (the bag is still finalized).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import signal
import subprocess
import sys
import time
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from swarm_core import footbot
from swarm_core.payload import PRESETS, PayloadError, load_payload_file, preset

METHODS = ("potential", "potential-refine", "oddrugs", "hybrid")
ROOT_RUNS = Path("runs")


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="swarm-launch", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    src = ap.add_mutually_exclusive_group()
    src.add_argument("--shape", choices=PRESETS, default="cross", help="payload preset")
    src.add_argument("--payload", metavar="FILE", help="payload outline file (JSON/YAML, metres)")
    ap.add_argument("--robots", "-n", type=int, default=10)
    ap.add_argument("--method", choices=METHODS, default="potential")
    ap.add_argument("--placement", choices=("cluster", "ring"), default="cluster")
    ap.add_argument("--duration", type=float, default=60.0, help="simulated seconds")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--mode", choices=("lockstep", "realtime"), default="lockstep")
    ap.add_argument("--rate-factor", type=float, default=1.0, help="realtime mode: sim seconds per wall second")
    ap.add_argument("--params", metavar="FILE.yaml", help="ROS parameters for any node (ros__parameters YAML)")
    ap.add_argument("--record", metavar="PATH.mcap", help="bag path (default: a timestamped run folder under runs/)")
    ap.add_argument("--no-record", action="store_true", help="do not record a bag")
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


@dataclass
class Child:
    name: str
    proc: subprocess.Popen
    log: Path
    essential: bool = True
    expected_exit: bool = False

    def tail(self, n=8) -> str:
        try:
            return "\n".join(self.log.read_text(errors="replace").splitlines()[-n:])
        except OSError:
            return "(no log)"


@dataclass
class Live:
    t: float = 0.0
    wall0: float = 0.0
    t0: float | None = None
    com_error: float = float("nan")
    viable: bool = False
    failed: list = field(default_factory=list)
    status: dict = field(default_factory=dict)
    ticks: int = 0


def run_dir_for(opts) -> tuple[Path, Path | None]:
    if opts.record:
        bag = Path(opts.record)
        return bag.with_suffix(""), bag
    stamp = time.strftime("%Y%m%d-%H%M%S")
    d = ROOT_RUNS / f"{stamp}-{opts.shape if not opts.payload else Path(opts.payload).stem}-{opts.method}" \
                    f"-n{opts.robots}-s{opts.seed}"
    return d, (None if opts.no_record else d / "run.mcap")


class Launcher:
    def __init__(self, opts):
        self.o = opts
        self.children: list[Child] = []
        self.stop_signal = None
        self.run_dir, self.bag = run_dir_for(opts)
        self.logs = self.run_dir / "logs" if not opts.record else Path(str(self.run_dir) + ".logs")
        self.env = dict(os.environ)
        dom = opts.domain_id if opts.domain_id is not None else \
            int(os.environ["ROS_DOMAIN_ID"]) if os.environ.get("ROS_DOMAIN_ID", "").isdigit() else os.getpid() % 100 + 1
        self.domain = dom
        self.env.update(ROS_DOMAIN_ID=str(dom), ROS_AUTOMATIC_DISCOVERY_RANGE=opts.discovery, PYTHONUNBUFFERED="1")
        self.env.pop("ROS_LOCALHOST_ONLY", None)
        self.names = [f"fb{i}" for i in range(opts.robots)]

    # ---- processes --------------------------------------------------------------------------------------------
    def spawn(self, name, args, essential=True):
        self.logs.mkdir(parents=True, exist_ok=True)
        log = self.logs / f"{name}.log"
        f = open(log, "w")
        # args: module, its own arguments, then (optionally) "--ros-args ..."; every node runs on sim time
        ros = ["-p", "use_sim_time:=true"] + (["--params-file", self.o.params] if self.o.params else [])
        if "--ros-args" not in args:
            args = [*args, "--ros-args"]
        proc = subprocess.Popen([sys.executable, "-m", *args, *ros], stdout=f, stderr=subprocess.STDOUT,
                                env=self.env, start_new_session=True)
        f.close()
        c = Child(name, proc, log, essential)
        self.children.append(c)
        return c

    def stop_children(self, names=None, timeout=8.0):
        chosen = [c for c in self.children if (names is None or c.name in names) and c.proc.poll() is None]
        for c in chosen:
            c.expected_exit = True
            try:
                c.proc.send_signal(signal.SIGINT)
            except ProcessLookupError:
                pass
        end = time.monotonic() + timeout
        for c in chosen:
            try:
                c.proc.wait(max(0.1, end - time.monotonic()))
            except subprocess.TimeoutExpired:
                os.killpg(c.proc.pid, signal.SIGKILL)
                c.proc.wait()

    def dead(self):
        return [c for c in self.children if c.proc.poll() is not None and not c.expected_exit]

    # ---- planning (oddrugs, hybrid) -----------------------------------------------------------------------------
    def plan_slots(self, node, payload, poses):
        from geometry_msgs.msg import Point
        from scipy.optimize import linear_sum_assignment
        from rclpy.executors import SingleThreadedExecutor
        from swarm_msgs.srv import PlanGrasp
        from swarm_ros_util import call_service
        cli = node.create_client(PlanGrasp, "/plan_grasp")
        # grasp candidates: where a robot's centre is when it touches the payload, 128 of them as in the reference
        # code's discretization (finer steps would leave OddRuGS's random walk too short to spread in 1000 steps)
        full = payload.robot_ring(clearance=0.002, spacing=0.005)
        ring = full[np.round(np.linspace(0, len(full), 128, endpoint=False)).astype(int)]
        req = PlanGrasp.Request(vertices=[Point(x=float(x), y=float(y)) for x, y in ring],
                                com=Point(x=float(payload.com[0]), y=float(payload.com[1])),
                                num_robots=self.o.robots, algorithm=self.o.planner_algorithm, seed=self.o.seed,
                                min_spacing=2 * footbot.RADIUS + 0.01, time_limit=10.0)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        res, why = call_service(cli, req, executor, timeout=60.0, wait=self.o.startup_timeout)
        executor.remove_node(node)
        if res is None or not res.success:
            raise RuntimeError("the planner did not come up (no /plan_grasp)" if why == "unavailable" else
                               f"planning failed: {res.message if res else why}")
        slots = np.array([[p.x, p.y] for p in res.positions])
        cost = np.hypot(*(poses[:, None, :2] - slots[None, :, :]).transpose(2, 0, 1))
        rows, cols = linear_sum_assignment(cost)
        goals = np.zeros_like(slots)
        goals[rows] = slots[cols]
        print(f"plan ({res.algorithm}): CoM error {res.com_error * 100:.2f} cm, supported {res.supported}, "
              f"{res.message}")
        return goals, res

    # ---- the run ----------------------------------------------------------------------------------------------
    def run(self) -> int:
        o = self.o
        payload = self.payload = load_payload_file(o.payload) if o.payload else preset(o.shape)
        from swarm_sim.placement import initial_poses
        poses = initial_poses(payload, o.robots, o.placement, o.seed)
        planned = o.method in ("oddrugs", "hybrid")
        meta = json.dumps({k: v for k, v in vars(o).items()})
        if self.bag:
            self.bag.parent.mkdir(parents=True, exist_ok=True)
            self.spawn("recorder", ["swarm_bringup.recorder", str(self.bag), "--ros-args", "-p",
                                    f"metadata:={json.dumps(meta)}"])
        print(f"run folder {self.run_dir} (ROS_DOMAIN_ID={self.domain}, {o.discovery.lower()} discovery)")
        import rclpy
        # the launcher's own node (progress, planning client) joins the run's graph, not the shell's
        os.environ.update({k: self.env[k] for k in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE")})
        from rclpy.signals import SignalHandlerOptions
        # the launcher handles SIGINT/SIGTERM itself (stop the children in order, finalize the bag)
        rclpy.init(domain_id=self.domain, signal_handler_options=SignalHandlerOptions.NO)
        node = rclpy.create_node("swarm_launch")
        try:
            goals = None
            self.spawn("planner", ["oddrugs_planner.node"], essential=False)
            if planned:
                goals, _ = self.plan_slots(node, payload, poses)
            # the simulator before the agents: in LOCALHOST discovery only the first 32 participants on the machine
            # are announced to, and every agent must find the simulator (agents need not find each other); with
            # 50 agent processes started first, the simulator could come 51st and some agents never found it
            self.start_sim(payload, poses, planned)
            self.start_agents(goals)
            return self.monitor(node)
        finally:
            node.destroy_node()
            rclpy.try_shutdown()

    def start_agents(self, goals):
        o = self.o
        common = {"swarm_size": o.robots, "refine": o.method == "potential-refine",
                  "hold_then_refine": o.method == "hybrid"}
        if o.method == "potential-refine":
            # one dispersion, then the refinement: the paper's wall-follow loops would leave it no time in 60 s
            common["loops"] = 0
        if goals is not None:
            # the planned methods' travel lane: a circle round the CoM that clears the payload and the held slots
            common["lane_radius"] = float(np.hypot(*(self.payload.vertices - self.payload.com).T).max()
                                          + footbot.RADIUS * 3 + 0.05)
        yaml_lines = ["/**:", "  ros__parameters:"] + [f"    {k}: {json.dumps(v)}" for k, v in common.items()]
        if goals is not None:
            for n, g in zip(self.names, goals):
                yaml_lines += [f"/{n}/agent:", "  ros__parameters:", f"    goal: [{float(g[0])!r}, {float(g[1])!r}]"]
        self.logs.mkdir(parents=True, exist_ok=True)
        pfile = self.logs / "agents.yaml"
        pfile.write_text("\n".join(yaml_lines) + "\n")
        k = max(1, o.agents_per_process)
        for i in range(0, len(self.names), k):
            group = self.names[i:i + k]
            args = ["swarm_agent.node", "--executor", o.executor]
            if k == 1:
                args += ["--ros-args", "-r", f"__ns:=/{group[0]}"]
            else:
                args += ["--robots", ",".join(group), "--ros-args"]
            args += ["--params-file", str(pfile)]
            self.spawn("agent-" + "-".join(group) if k > 1 else f"agent-{group[0]}", args, essential=False)

    def start_sim(self, payload, poses, planned):
        o = self.o
        args = ["swarm_sim.node", "--ros-args", "-p", f"num_robots:={o.robots}", "-p", f"seed:={o.seed}",
                "-p", f"duration:={float(o.duration)}", "-p", f"mode:={o.mode}", "-p", f"rate_factor:={o.rate_factor}",
                "-p", f"executor:={o.executor}", "-p", f"startup_timeout:={o.startup_timeout}",
                "-p", f"initial_poses:=[{', '.join(repr(float(x)) for x in poses.reshape(-1))}]",
                "-p", f"publish_odom:={'true' if planned else 'false'}",
                "-p", f"min_subscribers:={2 if self.bag else 1}",
                "-p", f"state_subscribers:={1 + (1 if self.bag else 0) + max(0, o.wait_subscribers)}"]
        if self.bag:
            args += ["-p", "wait_for_readers:=[recorder]"]
        args += ["-p", f"payload_file:={o.payload}"] if o.payload else ["-p", f"payload_shape:={o.shape}"]
        self.sim = self.spawn("sim", args)

    def monitor(self, node) -> int:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from swarm_msgs.msg import AgentStatus, SwarmState
        from swarm_ros_util import RELIABLE, from_time_msg
        live = Live(wall0=time.monotonic())

        def on_state(m):
            self.last_state = m
            live.t = from_time_msg(m.header.stamp)
            if live.t0 is None:
                live.t0, live.wall0 = live.t, time.monotonic()
            live.com_error, live.viable, live.ticks = m.com_error, m.viable, m.tick
            live.failed = [r for r, f in zip(m.robots, m.failed) if f]

        node.create_subscription(SwarmState, "/swarm/state", on_state, RELIABLE)
        node.create_subscription(AgentStatus, "/swarm/status", lambda m: live.status.__setitem__(m.robot, m), RELIABLE)
        ex = SingleThreadedExecutor()
        ex.add_node(node)
        tty = sys.stdout.isatty() and not self.o.quiet
        last_print = 0.0
        reported = set()
        code = 0
        while True:
            try:
                ex.spin_once(timeout_sec=0.1)
            except rclpy.executors.ExternalShutdownException:
                self.stop_signal = self.stop_signal or signal.SIGINT
            if self.stop_signal:
                code = 130 if self.stop_signal == signal.SIGINT else 143
                print(f"\n{signal.Signals(self.stop_signal).name}: stopping the run")
                break
            for c in self.dead():
                if c.name in reported or c is self.sim:
                    continue
                reported.add(c.name)
                what = "error" if c.essential else "warning"
                print(f"\n{what}: {c.name} died (exit {c.proc.returncode}); its last lines:\n{c.tail()}")
                if c.essential:
                    code = 3
            if code:
                break
            if self.sim.proc.poll() is not None:
                if self.sim.proc.returncode != 0:
                    print(f"\nerror: the simulator exited with {self.sim.proc.returncode}; last lines:\n"
                          f"{self.sim.tail(12)}")
                    code = 3
                break
            now = time.monotonic()
            if (tty and now - last_print > 0.25) or (not tty and not self.o.quiet and now - last_print > 5.0):
                last_print = now
                rtf = (live.t - (live.t0 or 0)) / max(1e-9, now - live.wall0) if live.t0 is not None else 0.0
                ready = sum(1 for s in live.status.values() if s.ready)
                err = "   -   " if not math.isfinite(live.com_error) else f"{live.com_error * 100:6.2f} cm"
                line = (f"t {live.t:6.1f}/{self.o.duration:g} s  x{rtf:5.1f}  CoM error {err}  "
                        f"viable {'yes' if live.viable else 'no '}  ready {ready}/{self.o.robots}  "
                        f"failed {len(live.failed)}")
                print(("\r" + line) if tty else line, end="" if tty else "\n", flush=True)
        if tty:
            print()
        return code

    def finish(self, code: int) -> int:
        # agents and planner first, the recorder last so it sees the end of the run
        self.stop_children([c.name for c in self.children if c.name != "recorder"])
        time.sleep(0.3)
        self.stop_children(["recorder"], timeout=15.0)
        last = getattr(self, "last_state", None)
        if not self.bag and last is not None:
            from swarm_ros_util import from_time_msg
            shares = ", ".join(f"{r} {v:.3f}" for r, v, c in zip(last.robots, last.load_shares, last.contact) if c)
            err = "-" if math.isnan(last.com_error) else f"{last.com_error * 100:.2f} cm"
            failed = [r for r, f in zip(last.robots, last.failed) if f]
            print(f"summary (live, not recorded): t {from_time_msg(last.header.stamp):.1f} s, "
                  f"final CoM error {err}, viable {last.viable}; load shares {shares or '-'}"
                  + (f"; failed {', '.join(failed)}" if failed else ""))
            if code == 0 and not last.viable:
                code = 1
        if self.bag and self.bag.exists():
            from .bag import BagError, format_summary, summary
            try:
                s = summary(self.bag)
            except BagError as exc:
                print(f"no summary: {exc}")
                return code or 3
            (self.bag.parent / f"{self.bag.stem}.summary.json").write_text(json.dumps(s, indent=2))
            print(format_summary(s))
            if self.o.plot:
                from .bag import load_run
                from .figures import plot_run
                png = self.bag.with_suffix(".png")
                plot_run(load_run(self.bag), png, title=f"{self.o.shape} / {self.o.method} / {self.o.robots} robots")
                print(f"  figure        {png}")
            if code == 0 and not s["final_viable"]:
                code = 1
        return code


def main(argv=None) -> int:
    opts = build_parser().parse_args(argv)
    try:
        if opts.robots < 1:
            raise ValueError(f"--robots must be at least 1, got {opts.robots}")
        if opts.duration <= 0:
            raise ValueError(f"--duration must be positive, got {opts.duration}")
        if opts.params and not Path(opts.params).is_file():
            raise ValueError(f"--params: no such file {opts.params}")
        if opts.domain_id is not None and not 0 <= opts.domain_id <= 101:
            raise ValueError(f"--domain-id must be in 0..101, got {opts.domain_id}")
        if opts.payload:
            load_payload_file(opts.payload)
    except (ValueError, PayloadError) as exc:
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
    except RuntimeError as exc:
        print(f"error: {exc}")
        code = 3
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        code = 2
    finally:
        code = la.finish(code)
    return code


if __name__ == "__main__":
    sys.exit(main())
