"""The run's composition: which nodes run, in which processes, with which parameters (pure: no rclpy).

Every node's parameters are written once, as one ROS parameter YAML file that every process reads
(``--params-file``); a user's ``--params`` file is read after it and overrides it.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from oddrugs_planner import slots
from swarm_agent import methods
from swarm_agent.controller import LANE_CLEARANCE
from swarm_core import actuators, bundles, footbot, run, sensors, transport
from swarm_core.payload import Payload, beacon_range_for
from swarm_view import foxglove_view


@dataclass
class Process:
    name: str                 # the child's name (its log file)
    module: str               # python -m MODULE
    args: list = field(default_factory=list)
    ros_args: list = field(default_factory=list)
    essential: bool = True    # its death ends the run
    robots: list = field(default_factory=list)   # an agent process: its robots
    bundle: str = ""          # an agent process whose lockstep traffic travels in bundles: its group


def agent_groups(names: list, per_process: int, bundle: bool = False) -> list[Process]:
    """Agent processes: ``per_process`` agent nodes each (1: one namespaced node per process). ``bundle``: the
    processes of several agents exchange one bundle per tick each way with the simulator (group g0, g1, ...)."""
    k = max(1, per_process)
    out = []
    for j, i in enumerate(range(0, len(names), k)):
        group = names[i:i + k]
        if k == 1:
            out.append(Process(f"agent-{group[0]}", "swarm_agent.node", ros_args=["-r", f"__ns:=/{group[0]}"],
                               essential=False, robots=group))
        else:
            label = group[0] if len(group) == 1 else f"{group[0]}..{group[-1]}"     # (a file name: kept short)
            tag = f"g{j}" if bundle else ""
            out.append(Process(f"agent-{label}", "swarm_agent.node",
                               args=["--robots", ",".join(group)] + (["--bundle", tag] if tag else []),
                               essential=False, robots=group, bundle=tag))
    return out


def bundle_readers(procs: list[Process], recording: bool) -> None:
    """The bundled agent processes wait, before their first answer, for the simulator's reader and the recorder's."""
    for p in procs:
        if p.bundle:
            p.args += ["--bundle-readers", str(2 if recording else 1)]


def bundle_groups(procs: list[Process]) -> dict:
    """{group: robots} of the agent processes that use bundles."""
    return {p.bundle: list(p.robots) for p in procs if p.bundle}


def lane_radius(payload: Payload) -> float:
    """The planned methods' travel lane: a circle round the CoM that clears the payload and the held slots."""
    return float(np.hypot(*(payload.vertices - payload.com).T).max() + LANE_CLEARANCE)


def lane_outline(payload: Payload) -> list[float]:
    """The planned methods' outline lane: the payload's outline in the world frame at launch (x0, y0, x1, y1, ...;
    the payload's own frame, where the slots are planned), which the agents follow at ``lane_offset``."""
    return [float(v) for xy in np.asarray(payload.vertices, float) for v in xy]


DURATION = 60.0              # [s] a run's default length in sim time ...
TRANSPORT_DURATION = 180.0   # ... and a transport run's (the distribution, then the way to the goal)


def duration_of(opts) -> float:
    """``--duration``, or its default: longer for a transport run (``--goal``, ``--goal-file``)."""
    if opts.duration is not None:
        return float(opts.duration)
    return TRANSPORT_DURATION if getattr(opts, "goal", None) or getattr(opts, "goal_file", None) else DURATION


def parameters(opts, names: list, payload: Payload, poses: np.ndarray, goals, recording: bool,
               metadata: str = "", groups: dict | None = None) -> dict:
    """Every node's ROS parameters for this run, as a ``ros__parameters`` mapping keyed by node name; ``groups``:
    the bundle groups ({group: robots}) of the agent processes."""
    method = methods.get(opts.method)
    contract = run.run_values(getattr(opts, "tick_rate", run.DEFAULT_TICK_RATE), opts.robots, opts.seed,
                              duration_of(opts), opts.mode, opts.rate_factor)
    sim = {**contract["swarm_sim"], "executor": opts.executor,
           "startup_timeout": float(opts.startup_timeout),
           "initial_poses": [float(x) for x in np.asarray(poses).reshape(-1)],
           "publish_odom": method.needs_odometry, "min_subscribers": 2 if recording else 1,
           "state_subscribers": 1 + (1 if recording else 0) + max(0, opts.wait_subscribers)}
    if recording:
        sim["wait_for_readers"] = ["recorder"]
    if getattr(opts, "foxglove", None) is not None and opts.wait_subscribers > 0:
        sim["wait_for_viewers"] = [foxglove_view.BRIDGE_NODE]      # the live view sees the run from tick 0 on
    if getattr(opts, "fault", None):
        sim["faults"] = list(opts.fault)
    if getattr(opts, "faults", None):
        sim["faults_file"] = str(opts.faults)
    if getattr(opts, "fail_rate", 0.0):
        sim["fail_rate"] = float(opts.fail_rate)
    if getattr(opts, "malicious", None):
        sim["malicious"] = list(opts.malicious)
    if getattr(opts, "external", None):
        sim["external"] = list(opts.external)
    scale = getattr(opts, "scale_factor", 1.0)
    if scale != 1.0:
        sim["payload_scale"] = float(scale)
    # a user's payload or a scaled preset: the back rows of a big cluster must hear the CoM (the presets as they are
    # keep the foot-bot's own range for the beacon)
    if scale != 1.0 or opts.payload:
        sim["beacon_range"] = beacon_range_for(payload, footbot.RAB_RANGE, poses)
    if getattr(opts, "goals", None):      # collective transport: the goal beacon and a ground the swarm can slide on
        sim.update(transport.simulator_parameters(opts.goals))
    if opts.payload:
        sim["payload_file"] = str(opts.payload)
    else:
        sim["payload_shape"] = opts.shape
    # agents keep time from their input stamps (swarm_agent.node): no /clock subscription for them
    agents = {"use_sim_time": False, "method": method.name, **contract["agent"]}
    if getattr(opts, "dispersion", None):
        agents["dispersion"] = opts.dispersion
    if goals is not None:
        agents["lane_radius"] = lane_radius(payload)
        agents["lane_outline"] = lane_outline(payload)
        if method.params_with().replan:
            agents["plan"] = json.dumps(slots.plan_description(payload, names, goals, opts.planner_algorithm,
                                                               opts.seed))
        sim["slots"] = [float(v) for g in goals for v in g[:2]]
    # (a later entry of a parameter file overrides an earlier one: "/**" first)
    # the planner keeps no time (it answers requests): off /clock, which cost an idle planner 3-7 ms of CPU a tick
    # the simulator is the clock: on sim time it subscribed to its own /clock, a delivery a tick to read nothing
    sim["use_sim_time"] = False
    out = {"/**": {"use_sim_time": True}, "swarm_sim": sim, "/**/agent": agents,
           "oddrugs_planner": {"use_sim_time": False}}
    if goals is not None:
        for n, g in zip(names, goals):
            out[f"/{n}/agent"] = {"goal": [float(g[0]), float(g[1])]}
    for spec in getattr(opts, "malicious", None) or []:
        robot, _, attack = spec.partition(":")
        out.setdefault(f"/{robot}/agent", {})["attack"] = attack
    if groups:
        sim["bundles"] = bundles.format_groups(groups)
    if recording:
        out["recorder"] = {"metadata": metadata}
        if groups:               # the recorder writes these from the bundles, into the robots' own channels
            units = [u.NAME for u in sensors.UNITS] + [actuators.actuation.NAME]
            out["recorder"]["bundled_topics"] = [f"/{r}/{u}" for rs in groups.values() for r in rs for u in units]
    return out


def write_parameters(params: dict, path: Path) -> Path:
    """The parameters as one ROS 2 parameter file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump({node: {"ros__parameters": p} for node, p in params.items()}, sort_keys=False))
    return path

