"""``swarm-launch``: start the whole graph (simulator, agents, planner, recorder), show progress, summarise the run
from its bag, and stop everything cleanly.

Each node runs in an OS process of its own (agents: ``--agents-per-process``, automatic above 20 robots), on one
ROS_DOMAIN_ID with localhost-only discovery by default. No child outlives the launcher, however it ends
(``kill -9`` included). Exit status: 0 the run finished viable; 1 it finished not viable; 2 bad arguments or a node's
configuration error; 3 a node failed or the graph did not come up; 130/143 interrupted by SIGINT/SIGTERM (the bag
is still finalized).

The launcher's parts: :mod:`.composition` (which nodes, with which parameters), :mod:`.supervisor` (the processes),
:mod:`.live` (progress and summary), :mod:`.provenance` (the run's description in the bag); planning is
:mod:`oddrugs_planner.client`.
"""
from __future__ import annotations

import argparse
import math
import os
import shlex
import signal
import subprocess
import sys
import time
from pathlib import Path

from oddrugs_planner import grasp
from oddrugs_planner.client import PlanningError
from swarm_agent import methods
from swarm_agent.controller import DISPERSIONS
from swarm_core import attacks, bundles, footbot, run, support, transport
from swarm_core.payload import PRESETS, PayloadError, load_payload_file, preset, scaled
from swarm_core.usage import UsageError, check_writable
from swarm_ros_util import LAUNCHER_NODE
from swarm_sim.placement import NEAR_GAP, PLACEMENTS, PlacementError, initial_poses
from swarm_view import foxglove_view

from . import composition, dds, domains, graph, live, provenance
from .config import ConfigFileError, resolve_params
from .parameters import ParameterNameError, validate_file
from .supervisor import Supervisor

MAX_ROBOTS = 500             # hard limit of one run on one machine (500 start and run on 2 cores: README benchmark)
DOMAIN_CHECK = 1.5           # [s] of discovery before deciding that a domain is free


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Defaults shown once: not for options without one (None, flags) or whose help already says it."""

    def _get_help_string(self, action):
        if action.default is None or action.default is False or action.default == argparse.SUPPRESS \
                or "default" in (action.help or ""):
            return action.help
        return super()._get_help_string(action)


def build_parser(prog: str = "swarm-launch") -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0], formatter_class=HelpFormatter)
    src = ap.add_mutually_exclusive_group()
    src.add_argument("--shape", choices=tuple(PRESETS), default="cross", help="payload preset")
    src.add_argument("--payload", metavar="FILE", help="payload outline file (JSON/YAML, metres); overrides --shape")
    ap.add_argument("--scale", default=None, metavar="S|auto",
                    help="enlarge the payload S times (its CoM beacon's range with it); auto: 1 when the robots "
                         "fit round it, else the smallest size with 25 %% spare rim (e.g. cross x11 for 200 robots). "
                         "Default: auto for a preset, 1 for a --payload file (its size is physical: a swarm that "
                         "does not fit round it is refused)")
    ap.add_argument("--robots", "-n", type=int, default=10,
                    help=f"swarm size (at most as many as fit round the payload, and {MAX_ROBOTS})")
    ap.add_argument("--method", choices=methods.NAMES, default="potential",
                    help="; ".join(f"{m.name}: {m.summary}" for m in methods.METHODS.values()))
    ap.add_argument("--dispersion", choices=tuple(DISPERSIONS),
                    help="how the potential methods disperse under Eq. 1: step (the paper's reading: face F, a "
                         "bounded step, back to the payload) or slide (F along the payload's tangent, in contact); "
                         "default: the agents' (docs/controller.md)")
    ap.add_argument("--placement", choices=PLACEMENTS, default="cluster",
                    help="start: cluster (side by side beside the payload), ring (random, 0.3-0.8 m round it), "
                         "near (random, --near-gap m outside it; robots may bunch on one side) or around (the "
                         "paper's Fig. 2: one robot per sector of 360/n degrees, jittered, --near-gap m outside it)")
    ap.add_argument("--near-gap", type=float, nargs=2, default=list(NEAR_GAP), metavar=("MIN", "MAX"),
                    help="near and around placements: rim-to-payload distance range [m]")
    ap.add_argument("--duration", type=float, default=None,
                    help="simulated seconds (default 60; 180 with --goal or --goal-file)")
    goal = ap.add_mutually_exclusive_group()
    goal.add_argument("--goal", metavar="X,Y",
                      help="collective transport: once distributed, the swarm moves the payload's CoM to this world "
                           "point [m] (a goal beacon the robots hear; the ground becomes one the swarm can slide the "
                           "payload on: ground_friction 0.3)")
    goal.add_argument("--goal-file", metavar="FILE.yaml", help="the same along waypoints: a YAML/JSON list of [x, y]")
    ap.add_argument("--tick-rate", type=float, default=run.DEFAULT_TICK_RATE, metavar="HZ",
                    help="ticks per simulated second, for every node of the run (the simulator's and the agents' "
                         "tick_rate)")
    ap.add_argument("--seed", type=int, default=0, help="random seed (placement, noise, planner)")
    ap.add_argument("--mode", choices=("lockstep", "realtime"), default="lockstep",
                    help="lockstep: the simulator waits for every agent each tick (deterministic); realtime: "
                         "wall-clock pacing")
    ap.add_argument("--rate-factor", type=float, default=1.0, help="realtime mode: sim seconds per wall second")
    ap.add_argument("--params", metavar="FILE.yaml",
                    help="ROS parameters for any node (ros__parameters YAML): a path, or the name of an installed "
                         "file (agent, sim, noisy)")
    ap.add_argument("--record", metavar="PATH.mcap", help="bag path (default: run.mcap in a timestamped run folder)")
    ap.add_argument("--no-record", action="store_true", help="do not record a bag")
    ap.add_argument("--runs-dir", type=Path, default=Path("runs"), help="where the run folders go")
    ap.add_argument("--domain-id", type=int,
                    help="ROS_DOMAIN_ID (default: $ROS_DOMAIN_ID, else a free one); refused if another swarm graph "
                         "is on it")
    ap.add_argument("--discovery", choices=("LOCALHOST", "SUBNET"), default="LOCALHOST",
                    help="ROS_AUTOMATIC_DISCOVERY_RANGE for every node")
    ap.add_argument("--agent-prefix", metavar="CMD", default="",
                    help="start the agent processes behind this command, which must exec the rest where the agents "
                         "are to run (e.g. 'nsenter -t PID -n -m': another network namespace; "
                         "scripts/two_hosts.sh); with --discovery SUBNET")
    ap.add_argument("--transport", choices=bundles.TRANSPORTS, default="bundle",
                    help="lockstep traffic between the simulator and the agents: bundle (one message per agent "
                         "process and tick each way; the robots' own topics are still served to anyone who reads "
                         "them and recorded as they are) or topics (one message per robot and topic)")
    ap.add_argument("--agents-per-process", default="auto", metavar="K|auto",
                    help="agent nodes per OS process; auto: one process per CPU core (1: full process isolation)")
    ap.add_argument("--executor", choices=("single", "events"), default="events", help="rclpy executor of sim/agents")
    ap.add_argument("--planner-algorithm", choices=("oddrugs", "exact"), default="oddrugs",
                    help="oddrugs/hybrid methods: the planner that places the robots")
    ap.add_argument("--wait-subscribers", type=int, default=0, metavar="N",
                    help="before the first tick, wait for N more readers of /swarm/state (a visualiser, a test)")
    ap.add_argument("--fault", action="append", default=[], metavar="ROBOT:KIND@T",
                    help="a fault during the run, repeatable: stop, remove, sensor=proximity|rab/drop|freeze, "
                         "join[=X,Y,YAW] (e.g. fb3:stop@20; a joining robot is absent until then)")
    ap.add_argument("--faults", metavar="FILE.yaml", help="a YAML list of faults ({robot, kind, t, sensor, mode, pose})")
    ap.add_argument("--malicious", action="append", default=[], metavar="ROBOT:ATTACK",
                    help="a malicious agent, repeatable: lie (announces ready, contact and DONE falsely), push (drives "
                         "into the payload), drag (drives along it); e.g. fb2:drag")
    ap.add_argument("--external", action="append", default=[], metavar="ROBOT",
                    help="a robot driven by your own controller, repeatable: no agent is started for it; the "
                         "simulator takes geometry_msgs/TwistStamped on /ROBOT/cmd_vel (in lockstep, the one "
                         "stamped with each tick: run your controller with use_sim_time)")
    ap.add_argument("--fail-rate", type=float, default=0.0, metavar="PER_MIN",
                    help="seeded random stop failures per robot per minute")
    ap.add_argument("--foxglove", type=int, nargs="?", const=foxglove_view.DEFAULT_PORT, metavar="PORT",
                    help="serve the run live to the Foxglove app on ws://127.0.0.1:PORT (default port "
                         f"{foxglove_view.DEFAULT_PORT}); with --wait-subscribers 1, tick 0 waits for the viewer")
    ap.add_argument("--plot", action="store_true", help="also write the run's figure next to the bag")
    ap.add_argument("--quiet", action="store_true", help="no live progress line")
    ap.add_argument("--progress-every", type=float, default=5.0, metavar="SIM_S",
                    help="without a terminal: one progress line every this many simulated seconds")
    ap.add_argument("--startup-timeout", type=float, default=60.0, help="wall seconds for the graph to come up")
    return ap


def run_paths(opts) -> tuple[Path, Path | None, Path]:
    """(run folder, bag or None, logs folder)."""
    if opts.record:
        bag = Path(opts.record)
        return bag.parent, bag, Path(str(bag.with_suffix("")) + ".logs")
    stamp = time.strftime("%Y%m%d-%H%M%S")
    d = opts.runs_dir / f"{stamp}-{opts.shape if not opts.payload else Path(opts.payload).stem}-{opts.method}" \
                        f"-n{opts.robots}-s{opts.seed}"
    return d, (None if opts.no_record else d / "run.mcap"), d / "logs"


def agents_per_process(opts, cores: int | None = None) -> int:
    """Agent nodes per OS process: ``--agents-per-process``, or by default one process per core (ROS 2
    composition: a 2-core machine cannot schedule 50 Python processes every tick, and each costs about 40 MB)."""
    if opts.agents_per_process != "auto":
        return int(opts.agents_per_process)
    if cores is None:
        cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 2)
    return max(1, math.ceil(opts.robots / max(1, cores)))


class Launcher:
    def __init__(self, opts):
        self.o = opts
        self.stop_signal = None
        self.end_reason = ""
        _, self.bag, self.logs = run_paths(opts)
        self.names = run.robot_names(opts.robots)
        self.params_file = self.logs / "params.yaml"
        self.live = None
        self.node = None
        self.sup = None
        self.domain = None
        self.lease = None          # this host's hold on the domain (domains.py), for the launcher's life
        self.dds_env = {}

    # ---- the domain -------------------------------------------------------------------------------------------
    def join_domain(self):
        """rclpy on the run's domain, checked free of another swarm graph (picked free when none was given)."""
        import rclpy
        from rclpy.signals import SignalHandlerOptions
        o = self.o
        given = o.domain_id if o.domain_id is not None else \
            int(os.environ["ROS_DOMAIN_ID"]) if os.environ.get("ROS_DOMAIN_ID", "").isdigit() else None
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = o.discovery
        os.environ.update(self.dds_env)
        os.environ.pop("ROS_LOCALHOST_ONLY", None)
        # a lease (domains.py) first: no two launchers on this host take the same id, even at the same moment;
        # then the graph: no other run (or orphans of one) on it, from any host
        tried = []
        for dom in [given] if given is not None else domains.candidates(os.getpid() * 7):
            lease = domains.take(dom)
            if lease is None:
                if given is not None:
                    raise UsageError(f"ROS_DOMAIN_ID={given} is held by another run's launcher on this host (pid "
                                     f"{domains.holder(given)}); stop it or pass another --domain-id")
                continue
            tried.append(dom)
            os.environ["ROS_DOMAIN_ID"] = str(dom)
            # the launcher handles SIGINT/SIGTERM itself (stop the children in order, finalize the bag)
            rclpy.init(domain_id=dom, signal_handler_options=SignalHandlerOptions.NO)
            node = rclpy.create_node(LAUNCHER_NODE)
            swarm, others = graph.graph_on_domain(node, DOMAIN_CHECK)
            if not swarm:
                self.node, self.domain, self.lease = node, dom, lease
                if others:
                    print(f"note: other nodes on ROS_DOMAIN_ID={dom}: {', '.join(others)}")
                return
            node.destroy_node()
            rclpy.try_shutdown()
            lease.release()
            if given is not None:
                raise UsageError(f"ROS_DOMAIN_ID={dom} already has nodes of a swarm graph ({', '.join(swarm)}): "
                                 "another run, or orphans of one; stop them or pass another --domain-id")
            if len(tried) >= 5:
                break
        raise UsageError(f"no free ROS_DOMAIN_ID among {tried or 'the ids 1-101 (every one held by a launcher)'}; "
                         "pass --domain-id")

    # ---- the run ----------------------------------------------------------------------------------------------
    def run(self) -> int:
        o = self.o
        payload = launch_payload(o)
        poses = initial_poses(payload, o.robots, o.placement, o.seed, o.near_gap)
        method = methods.get(o.method)
        recording = self.bag is not None
        k = agents_per_process(o)
        bundled = o.transport == "bundle" and o.mode == "lockstep"
        agent_procs = composition.agent_groups([n for n in self.names if n not in o.external], k, bundled)
        groups = composition.bundle_groups(agent_procs)
        composition.bundle_readers(agent_procs, recording)
        # launcher, simulator, planner, recorder, viewer bridge and the agents' processes
        participants = len(agent_procs) + 5
        dds_robots = o.robots if bundled else 0            # (the shared-memory segment is for bundled ticks)
        self.dds_env = dds.environment(participants, o.discovery, self.logs, robots=dds_robots)
        self.join_domain()
        env = dict(os.environ, ROS_DOMAIN_ID=str(self.domain), ROS_AUTOMATIC_DISCOVERY_RANGE=o.discovery,
                   PYTHONUNBUFFERED="1")
        env.update(self.dds_env)
        self.sup = Supervisor(self.logs, env, [self.params_file, *([o.params] if o.params else [])])
        meta = provenance.run_metadata(o, self.domain)
        params = composition.parameters(o, self.names, payload, poses, None, recording, meta, groups)
        composition.write_parameters(params, self.params_file)
        if recording:
            self.sup.spawn("recorder", "swarm_bags.recorder", [str(self.bag)])
        if o.foxglove is not None:
            self.sup.spawn("foxglove", "swarm_view.foxglove_bridge",
                           ["--port", str(o.foxglove)] + (["--wait-viewer"] if o.wait_subscribers > 0 else []),
                           essential=False)
            print(f"Foxglove: open ws://127.0.0.1:{o.foxglove} in the Foxglove app (Open connection -> Foxglove "
                  "WebSocket); layout: docs/foxglove-layout.json"
                  + ("; tick 0 waits for the viewer" if o.wait_subscribers > 0 else ""))
        where = f"bag {self.bag}" if recording else "not recorded"
        print(f"{where}; logs in {self.logs} (ROS_DOMAIN_ID={self.domain}, {o.discovery.lower()} discovery)")
        if o.scale == "auto" and o.scale_factor != 1.0:
            print(f"{o.robots} robots: payload scaled x{o.scale_factor:g} to {payload.name} so that they fit round "
                  "it (--scale to choose)")
        warning = balance_warning(payload, o.robots)
        if warning:
            print(warning)
        if "FASTRTPS_DEFAULT_PROFILES_FILE" in self.dds_env:
            why, _ = dds.plan(participants, dds_robots)
            print(f"{why} through the Fast DDS profile {self.dds_env['FASTRTPS_DEFAULT_PROFILES_FILE']}")
        if o.agents_per_process == "auto" and k > 1:
            print(f"{o.robots} robots: {k} agent nodes per process, one process per core (--agents-per-process 1 "
                  "for one process each)")
        self.sup.spawn("planner", "oddrugs_planner.node", essential=False)
        if method.needs_plan:
            from oddrugs_planner.client import plan_slots
            goals, res = plan_slots(self.node, payload, poses, o.planner_algorithm, o.seed, wait=o.startup_timeout)
            print(plan_line(res))
            composition.write_parameters(composition.parameters(o, self.names, payload, poses, goals, recording,
                                                                meta, groups), self.params_file)
        # the simulator before the agents: in LOCALHOST discovery only the first 32 participants on the machine
        # are announced to, and every agent must find the simulator (agents need not find each other); with
        # 50 agent processes started first, the simulator could come 51st and some agents never found it
        if graph.foreign_simulator(self.node):       # a second look, discovery having had more time
            raise UsageError(f"ROS_DOMAIN_ID={self.domain} has another run's simulator (/swarm/state is published); "
                             "pass another --domain-id")
        self.sim = self.sup.spawn("sim", "swarm_sim.node")
        prefix = shlex.split(o.agent_prefix)
        for p in agent_procs:
            self.sup.spawn(p.name, p.module, p.args + ["--executor", o.executor], p.ros_args, p.essential, prefix)
        code, self.live = live.watch(self.node, self.sup, self.sim, o, lambda: self.stop_signal)
        self.end_reason = self.live.end_reason
        return code

    def finish(self, code: int) -> int:
        if self.sup is None:                          # nothing was started
            return code
        # the simulator first, then the end of the run is announced, then the other nodes (the agents, the planner,
        # the viewer bridge) are stopped: the recorder, told that the simulator has exited, finishes as soon as its
        # backlog is written. Announced before the agents stop, not after: stopping 10-50 agent processes takes
        # seconds on a loaded machine, and a recorder that sees the simulator gone with no word from a launcher
        # gives up waiting (recorder.SIM_GONE_GRACE) and calls the bag incomplete. Without the announcement it waits
        # until the simulator has left the graph, which for a killed simulator is when DDS declares its
        # participant lost: about 20 s.
        self.sup.stop(["sim"])
        if self.node is not None:
            reason = self.end_reason or ("completed" if code in (0, 1) else f"launcher error (exit {code})")
            graph.announce_end(self.node, reason, code, reader=self.bag is not None and
                               any(c.name == "recorder" and c.proc.poll() is None for c in self.sup.children))
        self.sup.stop([c.name for c in self.sup.children if c.name != "recorder"])
        # the recorder finishes by itself once the simulator has left and its backlog is written: let it
        from swarm_bags.recorder import DRAIN_MAX
        for c in self.sup.children:
            if c.name == "recorder" and c.proc.poll() is None and self.stop_signal is None:
                try:
                    c.proc.wait(timeout=DRAIN_MAX + 5.0)
                except subprocess.TimeoutExpired:
                    pass
        self.sup.stop(["recorder"], timeout=15.0)
        if self.node is not None:
            import rclpy
            self.node.destroy_node()
            rclpy.try_shutdown()
        return live.report(code, self.live, self.bag, self.o)


PLAN_HINT_ERROR = 0.01        # [m] an OddRuGS launch plan farther off than this gets the hint to try the exact planner


def plan_line(res) -> str:
    """The launcher's line about its launch plan; an OddRuGS plan more than ``PLAN_HINT_ERROR`` off the CoM adds
    that the exact planner may do better (on the example payload files it did at every size measured: README,
    planner benchmark, "The launch plans of the large-swarm runs")."""
    line = (f"plan ({res.algorithm}): CoM error {res.com_error * 100:.2f} cm, supported {res.supported}, "
            f"{res.message}")
    if res.algorithm == "oddrugs" and res.com_error > PLAN_HINT_ERROR:
        line += "; --planner-algorithm exact may plan closer"
    return line


def balance_warning(payload, robots: int) -> str | None:
    """The launcher's line when no distribution of ``robots`` foot-bots round ``payload`` can balance it (the
    bound of :func:`swarm_core.support.com_reach`, robots as far off the payload as still carries); None when one
    may."""
    reach = support.com_reach(payload.vertices, payload.com, robots, footbot.RADIUS, footbot.CONTACT_TOLERANCE)
    if not reach > 0.0:
        return None
    return (f"warning: no support of {robots} robots balances {payload.name}: however they stand round it, their "
            f"centroid stays at least {reach * 1000:.1f} mm from its CoM (fewer robots, or a larger --scale)")


def launch_payload(opts):
    """The run's payload: the preset or file, scaled by ``--scale`` (resolved by :func:`validate`)."""
    base = load_payload_file(opts.payload) if opts.payload else preset(opts.shape)
    return scaled(base, getattr(opts, "scale_factor", 1.0))


def validate(opts):
    """Bad arguments: one line naming the problem (exit 2), before anything starts."""
    try:
        opts.goals = [transport.parse_goal(opts.goal)] if getattr(opts, "goal", None) else \
            transport.load_goal_file(opts.goal_file) if getattr(opts, "goal_file", None) else None
    except transport.GoalError as exc:
        raise UsageError(f"--goal{'-file' if getattr(opts, 'goal_file', None) else ''}: {exc}") from None
    opts.duration = composition.duration_of(opts)
    if opts.robots < 1:
        raise UsageError(f"--robots must be at least 1, got {opts.robots}")
    if opts.robots > MAX_ROBOTS:
        raise UsageError(f"--robots {opts.robots}: at most {MAX_ROBOTS} robots in one run on one machine")
    from oddrugs_planner.problem import MAX_ROBOTS as PLANNABLE
    if methods.get(opts.method).needs_plan and opts.robots > PLANNABLE:
        raise UsageError(f"--robots {opts.robots}: method {opts.method} plans its slots, and the planner takes at most "
                         f"{PLANNABLE} robots (the potential methods take up to {MAX_ROBOTS})")
    for name in ("duration", "startup_timeout", "rate_factor", "progress_every", "tick_rate"):
        x = getattr(opts, name)
        if not (math.isfinite(x) and x > 0):
            raise UsageError(f"--{name.replace('_', '-')} must be positive, got {x}")
    if opts.domain_id is not None and not 0 <= opts.domain_id <= 101:
        raise UsageError(f"--domain-id must be in 0..101, got {opts.domain_id}")
    if opts.agents_per_process != "auto":
        try:
            k = int(opts.agents_per_process)
        except ValueError:
            k = 0
        if k < 1:
            raise UsageError(f"--agents-per-process must be a positive integer or auto, got {opts.agents_per_process}")
    if opts.wait_subscribers < 0:
        raise UsageError(f"--wait-subscribers must not be negative, got {opts.wait_subscribers}")
    if opts.params:
        opts.params = str(resolve_params(opts.params))
        validate_file(opts.params, run.run_values(opts.tick_rate, opts.robots, opts.seed, opts.duration, opts.mode,
                                                  opts.rate_factor))
    base = load_payload_file(opts.payload) if opts.payload else preset(opts.shape)
    if opts.scale is None:            # a preset is a demo and may grow; a user's payload file keeps its size
        opts.scale = "1" if opts.payload else "auto"
    if opts.scale == "auto":
        opts.scale_factor = grasp.auto_scale(base.vertices, opts.robots)
    else:
        try:
            opts.scale_factor = float(opts.scale)
        except ValueError:
            opts.scale_factor = float("nan")
        if not (math.isfinite(opts.scale_factor) and opts.scale_factor > 0):
            raise UsageError(f"--scale must be a positive number or auto, got {opts.scale}")
    payload = scaled(base, opts.scale_factor)
    # (512 candidates, the planner's, could never place more than 512 robots)
    fit = grasp.fit_count(payload.vertices, count=grasp.candidates_for(opts.robots))
    if opts.robots > fit:
        raise UsageError(f"--robots {opts.robots}: only {fit} foot-bots fit round the payload "
                         f"'{payload.name}' (1 cm apart, touching it); a larger --scale S (or --scale auto) "
                         "enlarges it")
    if opts.record and not opts.no_record:
        check_writable(opts.record, "--record")
    if opts.foxglove is not None:
        foxglove_view.check_port(opts.foxglove)
    from swarm_sim import faults
    names = run.robot_names(opts.robots)
    try:
        plan = [faults.parse(f, names) for f in opts.fault]
        if opts.faults:
            opts.faults = str(Path(opts.faults).resolve())
            plan += faults.load_file(opts.faults, names)
        faults.random_failures(names, opts.fail_rate, opts.duration, opts.seed)
        faults.validate_schedule(plan)
    except faults.FaultError as exc:
        raise UsageError(str(exc)) from None
    for robot in opts.external:
        if robot not in names:
            raise UsageError(f"--external {robot}: no robot {robot!r} in this run (fb0..fb{opts.robots - 1})")
    for spec in opts.malicious:
        try:
            attacks.parse(spec, names)
        except ValueError as exc:
            raise UsageError(f"--malicious {exc}") from None


def main(argv=None, prog: str = "swarm-launch") -> int:
    opts = build_parser(prog).parse_args(argv)
    try:
        validate(opts)
    except (UsageError, PayloadError, ConfigFileError, ParameterNameError) as exc:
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
    except (PlacementError, UsageError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        la.end_reason = f"refused: {exc}"
        code = 2
    except OSError as exc:                # a run or log folder that cannot be written, a child that cannot start
        print(f"error: {exc}", file=sys.stderr)
        la.end_reason = f"failed: {exc}"
        code = 3
    except PlanningError as exc:          # planning failed, the planner did not come up
        print(f"error: {exc}", file=sys.stderr)
        la.end_reason = f"planning failed: {exc}"
        code = 3
    finally:
        code = la.finish(code)
    return code


if __name__ == "__main__":
    sys.exit(main())
