"""The tick of a run, one definition for every loop (pure: no rclpy): the simulator node's lockstep and realtime
loops and the offline closed loop all run :func:`run`.

A tick: the faults due now strike (a loop function's PreStep, :mod:`swarm_sim.faults`) -> every robot senses -> the
loop presents the readings (the node publishes them) -> unless the run is over, the controllers answer (the node
waits for its agents; the offline loop steps the controllers) -> their broadcasts take effect for the next tick's
readings and their commands drive the world through one step.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from . import faults


@dataclass
class Answers:
    """What the controllers said in one tick: {robot: (linear, angular)}, {robot: broadcast bytes} and {robot:
    gripper shut} (a robot not in ``grips`` keeps its gripper as it is)."""
    commands: dict = field(default_factory=dict)
    data: dict = field(default_factory=dict)
    grips: dict = field(default_factory=dict)


def run(world, schedule: faults.Schedule, finished: Callable[[], bool], present: Callable, answer: Callable,
        struck: Callable | None = None, stopped: Callable[[], bool] = lambda: False) -> None:
    """Run ticks until ``finished()`` after a tick's readings were presented (or ``stopped()``, e.g. ROS shut down).

    ``struck(fault, kind)`` hears of each fault as it strikes; ``present(sensed)`` gets every tick's readings;
    ``answer(sensed) -> Answers`` the controllers' answers (not asked in the tick that finishes the run)."""
    while not stopped():
        for f in schedule.due(world.t):
            kind = faults.apply(world, f)
            if struck is not None:
                struck(f, kind)
        sensed = world.sense()
        present(sensed)
        if finished():
            return
        said = answer(sensed)
        for name, data in said.data.items():
            world.set_rab_data(name, data)
        # in the robots' order, whatever order the answers came in: a gripper is a joint, and the order of the
        # joints in the space is the order the physics solves them in (a run must not depend on message timing)
        for name in sorted(said.grips, key=world.index.__getitem__):
            world.set_grip(name, said.grips[name])
        world.step(said.commands)
