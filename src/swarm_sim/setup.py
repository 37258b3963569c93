"""A run's set-up, from the simulator's parameters (pure: no rclpy): the payload, the robots' names and poses, the
world's configuration, the fault schedule, the malicious and the externally driven robots, checked, and the world
built from them. The simulator node and the offline runner build their worlds here."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from swarm_core import attacks, run
from swarm_core.payload import Payload, load_payload_file, make_payload, preset, scaled

from . import faults
from .config import WorldConfig
from .placement import initial_poses
from .world import World


class SetupError(ValueError):
    """Parameters that make no run: one line naming the problem."""


@dataclass
class RunSetup:
    payload: Payload
    names: list
    poses: np.ndarray                      # n x 3 initial poses (world frame); an absent robot's is where it joins
    config: WorldConfig
    plan: list = field(default_factory=list)             # the faults (swarm_sim.faults.Fault)
    malicious: dict = field(default_factory=dict)        # robot -> swarm_core.attacks.Attack
    external: set = field(default_factory=set)           # robots driven by a foreign controller
    waypoints: list = field(default_factory=list)        # the transport's goals after the first, [(x, y), ...]

    @property
    def absent(self) -> set:
        """Robots that join during the run: absent until then."""
        return faults.joiners(self.plan)

    def schedule(self) -> faults.Schedule:
        return faults.Schedule(self.plan)

    def world(self) -> World:
        w = World(self.payload, self.names, self.poses, self.config, absent=self.absent, waypoints=self.waypoints)
        for name, attack in self.malicious.items():
            w.set_malicious(name, attack)
        return w

    @classmethod
    def from_parameters(cls, g, world_fields) -> RunSetup:
        """From the simulator node's parameters (``g(name)`` -> value; ``world_fields``: the WorldConfig ones)."""
        names = [n for n in g("robot_names") if n]
        if not names:
            if g("num_robots") < 1:
                raise SetupError(f"num_robots must be at least 1, got {g('num_robots')}")
            names = run.robot_names(g("num_robots"), g("robot_prefix"))
        if len(set(names)) != len(names):
            raise SetupError(f"robot names must be unique: {names}")
        com = g("com")
        com = None if len(com) < 2 or any(math.isnan(c) for c in com) else com[:2]
        payload = load_payload_file(g("payload_file")) if g("payload_file") else preset(g("payload_shape"), com)
        if com is not None and g("payload_file"):
            payload = make_payload(payload.vertices, com, payload.name)
        payload = scaled(payload, g("payload_scale"))
        if g("tick_rate") <= 0:
            raise SetupError("tick_rate must be positive")
        cfg = WorldConfig(period=1.0 / g("tick_rate"), seed=g("seed"), **{k: g(k) for k in world_fields})
        ip = g("initial_poses")
        placement = g("placement") if len(ip) < 3 or any(math.isnan(x) for x in ip) else \
            np.asarray(ip, float).reshape(-1, 3)
        gap = g("near_gap")
        if len(gap) != 2:
            raise SetupError(f"parameter 'near_gap' must be [min, max], got {gap}")
        try:
            plan = [faults.parse(f, names) for f in g("faults") if f]
            if g("faults_file"):
                plan += faults.load_file(g("faults_file"), names)
            plan += faults.random_failures(names, g("fail_rate"), g("duration") or float("inf"), g("seed"))
            faults.validate_schedule(plan)
        except faults.FaultError as exc:
            raise SetupError(str(exc)) from None
        malicious = {}
        for spec in (m for m in g("malicious") if m):
            try:
                robot, attack = attacks.parse(spec, names)
            except ValueError as exc:
                raise SetupError(f"parameter 'malicious': {exc}") from None
            malicious[robot] = attack
        external = {n for n in g("external") if n}
        if external - set(names):
            raise SetupError(f"parameter 'external': no robot {', '.join(sorted(external - set(names)))} in this "
                             f"run ({', '.join(names)})")
        wp = [x for x in g("goal_waypoints") if not math.isnan(x)]
        if len(wp) % 2:
            raise SetupError(f"parameter 'goal_waypoints' must be [x1, y1, x2, y2, ...], got {len(wp)} numbers")
        if wp and not (math.isfinite(cfg.goal_x) and math.isfinite(cfg.goal_y)):
            raise SetupError("parameter 'goal_waypoints' needs the first goal in 'goal_x' and 'goal_y'")
        waypoints = [tuple(p) for p in np.asarray(wp, float).reshape(-1, 2).tolist()]
        poses = initial_poses(payload, len(names), placement, g("seed"), gap)
        return cls(payload, names, poses, cfg, plan, malicious, external, waypoints)
