"""The closed loop without ROS: World and one Controller per robot in one process (pure, no rclpy).

For controller development and fast tests only. Results quoted in the docs come from the real graph (launcher).
Same inputs as the graph: each controller sees only its robot's readings of the tick.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from swarm_agent.controller import Controller, Params, Reading, Sensors
from swarm_core import footbot
from swarm_core.payload import Payload
from swarm_sim.placement import initial_poses
from swarm_sim.world import World, WorldConfig


@dataclass
class OfflineRun:
    t: list = field(default_factory=list)
    com_error: list = field(default_factory=list)
    viable: list = field(default_factory=list)
    states: list = field(default_factory=list)
    world: World | None = None
    controllers: list = field(default_factory=list)


def run(payload: Payload, n: int, duration: float, placement="cluster", seed: int = 0,
        params: Params | dict | None = None, goals=None, config: WorldConfig | None = None) -> OfflineRun:
    names = [f"fb{i}" for i in range(n)]
    world = World(payload, names, initial_poses(payload, n, placement, seed), config or WorldConfig(seed=seed))
    base = params if isinstance(params, dict) else (params.__dict__ if params else {})
    ctrls = []
    for i, name in enumerate(names):
        d = dict(base, swarm_size=n)
        if goals is not None:
            d["goal"] = tuple(goals[i])
        ctrls.append(Controller(name, Params.from_dict(d)))
    out = OfflineRun(world=world, controllers=ctrls)
    while world.t < duration - 1e-9:
        sensed = world.sense()
        poses = world.poses() if goals is not None else None
        cmds = {}
        for i, (name, c) in enumerate(zip(names, ctrls)):
            s = Sensors(sensed.t, sensed.proximity[i], [Reading(r.sender, r.range, r.bearing, r.data)
                                                        for r in sensed.rab[i]],
                        tuple(poses[i]) if poses is not None else None)
            left, right = c.step(s)
            cmds[name] = footbot.wheels_to_twist(left, right)
            world.set_rab_data(name, c.broadcast())
        g = world.state()
        out.t.append(g.t)
        out.com_error.append(g.com_error)
        out.viable.append(g.viable)
        out.states.append([c.state for c in ctrls])
        world.step(cmds)
    return out
