"""The closed loop without ROS: World and one Controller per robot in one process (pure, no rclpy).

For controller development and fast tests only. Results quoted in the docs come from the real graph (launcher).
Same inputs as the graph: each controller sees only its robot's readings of the tick.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from oddrugs_planner import plan as planner
from oddrugs_planner import slots
from swarm_agent import methods
from swarm_agent.controller import Sensors
from swarm_bringup.composition import lane_outline, lane_radius
from swarm_core import attacks, footbot, invariants, memory, support, timeline, transport
from swarm_core import run as run_contract
from swarm_core.payload import Payload
from swarm_sim import loop as sim_loop
from swarm_sim.config import WorldConfig
from swarm_sim.placement import initial_poses
from swarm_sim.setup import RunSetup
from swarm_sim.world import World


def plan_goals(payload: Payload, n: int, placement="cluster", seed: int = 0, algorithm: str = "oddrugs"):
    """The launch plan of the planned methods without ROS: the launcher's request (:func:`slots.request_fields`)
    solved by the planner's pure core, one slot per robot (Hungarian). -> n x 2 goals."""
    r = planner.plan(**slots.request_fields(payload, n, algorithm, seed))
    if not r.success:
        raise ValueError(f"planning failed: {r.message}")
    return slots.assign(initial_poses(payload, n, placement, seed), r.positions)


def _replan(ctrls, desc: dict, t: float, answers: dict) -> None:
    """Give the re-plans that take effect at this tick (``answers``: roster -> assignment, one planner call per
    distinct roster), before the controllers step."""
    for c in ctrls:
        roster = c.replan_request
        if roster is None or t < c.replan_at - 1e-9:
            continue
        if roster not in answers:
            r = planner.plan(**slots.replan_fields(desc, roster))
            answers[roster] = slots.reassign(desc, roster, r.positions) if r.success else {}
        c.set_plan(roster, answers[roster].get(c.name), t)


@dataclass
class OfflineRun:
    t: list = field(default_factory=list)
    com_error: list = field(default_factory=list)
    viable: list = field(default_factory=list)
    live_com_error: list = field(default_factory=list)    # the paper's metric (every live robot)
    live_viable: list = field(default_factory=list)
    states: list = field(default_factory=list)
    com: list = field(default_factory=list)           # transport runs (a goal set): the CoM, its yaw, the forces
    yaw: list = field(default_factory=list)
    forces: list = field(default_factory=list)
    gripped: list = field(default_factory=list)
    world: World | None = None
    controllers: list = field(default_factory=list)


def run(payload: Payload, n: int, duration: float, placement="cluster", seed: int = 0,
        params=None, goals=None, config: WorldConfig | None = None, method: str = "potential",
        fault_specs=(), malicious: dict | None = None, plan_algorithm: str = "oddrugs",
        observe=None, waypoints=()) -> OfflineRun:
    """``params``: a Params or a dict of overrides of ``method``'s parameters; ``fault_specs``: as
    ``swarm-launch --fault`` takes them (a stopped or removed robot's controller no longer runs); ``malicious``:
    {robot: attack}, as ``swarm-launch --malicious`` sets them. With ``goals`` (the launch plan, made with
    ``plan_algorithm``), agents that re-plan get their answers from the planner's pure core, as the agent node gets
    them from ``/plan_grasp``, at the same tick (``replan_at``). ``observe(world, ground_truth)`` is called every
    tick before the world steps (the tests' invariant checks)."""
    from swarm_sim import faults
    names = run_contract.robot_names(n)
    m = methods.get(method)
    if config is None:
        config = WorldConfig(seed=seed, publish_odom=goals is not None or m.needs_odometry)
    run = RunSetup(payload, names, initial_poses(payload, n, placement, seed), config,
                   [faults.parse(f, names) for f in fault_specs],
                   {name: attacks.get(a) for name, a in (malicious or {}).items()}, waypoints=list(waypoints))
    world, schedule = run.world(), run.schedule()
    base = params if isinstance(params, dict) else (dict(params.__dict__) if params else {})
    ctrls = []
    for i, name in enumerate(names):
        d = dict(base, num_robots=n)
        if goals is not None:           # as the launcher sets them (composition.parameters)
            d["goal"] = tuple(goals[i])
            d.setdefault("lane_radius", lane_radius(payload))
            d.setdefault("lane_outline", tuple(lane_outline(payload)))
        if malicious and name in malicious:
            d["attack"] = malicious[name]
        ctrls.append(m.controller(name, m.params_with(d)))
    desc = slots.plan_description(payload, names, goals, plan_algorithm, seed) if goals is not None else None
    for c in ctrls:
        if desc is not None and c.p.replan:
            c.plan_roster = frozenset(names)
    answers: dict = {}
    out = OfflineRun(world=world, controllers=ctrls)
    units = world.units

    def answer(sensed):
        if desc is not None:
            _replan(ctrls, desc, sensed.t, answers)
        said = sim_loop.Answers()
        for i, (name, c) in enumerate(zip(names, ctrls)):
            if world.failed[i] or not world.present[i]:
                continue
            s = Sensors(sensed.t, **{u.FIELD: u.value(sensed.readings[u.NAME][i]) for u in units})
            left, right = c.step(s)
            said.commands[name] = footbot.wheels_to_twist(left, right)
            said.data[name] = c.broadcast()
            said.grips[name] = c.grip
        g = world.state()
        if observe is not None:
            observe(world, g)
        out.t.append(g.t)
        out.com_error.append(g.com_error)
        out.viable.append(g.viable)
        out.live_com_error.append(g.live_com_error)
        out.live_viable.append(g.live_viable)
        out.states.append([c.state for c in ctrls])
        if world.goal is not None:
            out.com.append(g.com.copy())
            out.yaw.append(float(g.payload_pose[2]))
            out.forces.append(g.forces)
            out.gripped.append(g.gripped)
        return said

    with memory.fewer_collections():          # a big swarm's readings: swarm_core.memory
        sim_loop.run(world, schedule, lambda: world.t >= duration - 1e-9, lambda sensed: None, answer)
    return out


def summary(r: OfflineRun) -> dict:
    """The run's metrics as the bag summary names them (swarm_bags.bag.summary), from the same implementations
    (swarm_core.timeline, support, invariants): both metrics' series, the final load-share spread, the drift."""
    from swarm_agent.states import State
    g = r.world.state()
    disperse = next((t for t, states in zip(r.t, r.states) if State.DISPERSE in states), math.nan)
    contact = np.asarray(g.contact, bool)
    moved, turned = r.world.payload_drift()
    return {**timeline.both(r.t, r.com_error, r.viable, r.live_com_error, r.live_viable, disperse),
            "dispersion_start_s": None if not math.isfinite(disperse) else disperse,
            "load_share_spread": support.load_spread(g.load_shares[contact]) if contact.any() else None,
            "payload_drift_m": moved, "payload_moved": invariants.drift_exceeded(moved, turned),
            "live_not_carrying": [n for n, x, c in zip(g.names, g.live, contact) if x and not c],
            "failed_robots": [n for n, f in zip(g.names, g.failed) if f],
            **transport_summary(r)}


def transport_summary(r: OfflineRun) -> dict:
    """The transport's metrics (:mod:`swarm_core.transport`), as the bag summary gives them; {} without a goal."""
    w = r.world
    if w.goal is None:
        return {}
    k0 = transport.start_index(r.gripped)
    start_error = r.live_com_error[k0] if k0 is not None else math.nan
    return transport.named(transport.metrics(r.t, r.com, r.yaw, r.forces, r.gripped, w.goals, start_error), w.names)
