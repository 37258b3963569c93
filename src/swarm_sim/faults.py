"""Faults of a run (pure): robots that stop, leave, lose a sensor or join mid-run, on a schedule.

The ARGoS counterpart is a loop function's PreStep: the tick loop (:mod:`swarm_sim.loop`) asks :meth:`Schedule.due`
once per tick, before it senses, and applies what is due (:func:`apply`). Each kind is one entry of :data:`KINDS`: what
it does to the world, whether it takes an argument, and what it means for the robot's agent (the lockstep barrier
stops waiting for it, or starts).

Kinds (a robot's agent is never told; it can only notice through its own sensors):

``stop``
    motors and range-and-bearing emitter die; the body stays where it is, a dead weight that carries nothing.
``remove``
    the robot is taken off the field (it leaves the payload and is no longer seen or heard).
``sensor``
    one sensor of the robot (``proximity`` or ``rab``) stops working while the robot keeps driving: ``drop`` (it
    reads nothing) or ``freeze`` (it repeats the reading of the tick the fault struck).
``join``
    a robot that was not there enters at a given pose (or its initial pose) and time: the swarm grows.

Specifications, as ``swarm-launch --fault`` takes them: ``ROBOT:KIND@T``, with ``sensor=UNIT/MODE`` for sensor
faults and ``join=X,Y,YAW`` for a join at a given pose, e.g. ``fb3:stop@30``, ``fb2:sensor=rab/drop@15``,
``fb10:join=0.8,0.0,3.14@20``. A YAML file is a list of ``{robot, kind, t, sensor, mode, pose}`` mappings.
"""
from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Kind:
    name: str
    apply: Callable          # (world, fault) -> None: the fault's effect, now
    argument: str = ""       # "sensor" (UNIT/MODE), "pose" (X,Y,YAW, optional) or "" (none)
    agent: str = ""          # what it means for the robot's agent: "fail" (no longer waited for), "join" (from now
    #                          on), "" (nothing: it goes on, and can only notice through its own sensors)


def _stop(world, f):
    world.set_failed(f.robot)


def _remove(world, f):
    world.set_failed(f.robot)
    world.remove(f.robot)


def _sensor(world, f):
    world.set_sensor_fault(f.robot, f.sensor, f.mode)


def _join(world, f):
    world.join(f.robot, f.pose or None)


KINDS: dict[str, Kind] = {k.name: k for k in (
    Kind("stop", _stop, agent="fail"),
    Kind("remove", _remove, agent="fail"),
    Kind("sensor", _sensor, argument="sensor"),
    Kind("join", _join, argument="pose", agent="join"),
)}
SENSORS = ("proximity", "rab")
MODES = ("drop", "freeze")
_SPEC = re.compile(r"^(?P<robot>[A-Za-z_][A-Za-z0-9_]*):(?P<kind>[a-z]+)(=(?P<arg>[^@]*))?@(?P<t>[^@]+)$")


class FaultError(ValueError):
    """A fault specification that cannot be: one line naming what is wrong."""


@dataclass(frozen=True)
class Fault:
    robot: str
    kind: str
    t: float                    # sim time [s] at which it strikes
    sensor: str = ""            # sensor faults: proximity | rab
    mode: str = ""              # sensor faults: drop | freeze
    pose: tuple = ()            # joins: (x, y, yaw) in world; () = the robot's initial pose

    def describe(self) -> str:
        extra = f" {self.sensor}/{self.mode}" if self.kind == "sensor" else \
            (f" at ({self.pose[0]:.2f}, {self.pose[1]:.2f})" if self.pose else "")
        return f"{self.robot} {self.kind}{extra} at t = {self.t:g} s"


def check(f: Fault, names) -> Fault:
    """``f`` if it can happen in a run of robots ``names``; otherwise :class:`FaultError` naming the problem."""
    if f.kind not in KINDS:
        raise FaultError(f"fault {f.robot}:{f.kind}: unknown kind {f.kind!r}; choose one of {', '.join(KINDS)}")
    if f.robot not in names:
        raise FaultError(f"fault {f.robot}:{f.kind}@{f.t:g}: no robot {f.robot!r} in this run "
                         f"({names[0]}..{names[-1]})" if names else f"fault {f.robot}: the run has no robots")
    if not (math.isfinite(f.t) and f.t >= 0):
        raise FaultError(f"fault {f.robot}:{f.kind}@{f.t}: the time must be a non-negative number of seconds")
    kind = KINDS[f.kind]
    if kind.argument == "sensor" and (f.sensor not in SENSORS or f.mode not in MODES):
        raise FaultError(f"fault {f.robot}:sensor: give sensor=UNIT/MODE with UNIT in {', '.join(SENSORS)} and MODE "
                         f"in {', '.join(MODES)} (e.g. {f.robot}:sensor=rab/drop@{f.t:g})")
    if kind.argument == "pose" and f.pose and (len(f.pose) != 3 or not all(math.isfinite(v) for v in f.pose)):
        raise FaultError(f"fault {f.robot}:join: the pose is X,Y,YAW (metres, radians), got {f.pose}")
    if not kind.argument and (f.sensor or f.mode or f.pose):
        raise FaultError(f"fault {f.robot}:{f.kind} takes no argument")
    return f


def parse(spec: str, names) -> Fault:
    """One ``ROBOT:KIND[=ARG]@T`` specification."""
    m = _SPEC.match(spec.strip())
    if not m:
        raise FaultError(f"fault {spec!r}: write ROBOT:KIND@T (e.g. fb3:stop@30; kinds: {', '.join(KINDS)})")
    robot, kind, arg = m["robot"], m["kind"], m["arg"]
    try:
        t = float(m["t"])
    except ValueError:
        raise FaultError(f"fault {spec!r}: {m['t']!r} is not a time in seconds") from None
    sensor = mode = ""
    pose: tuple = ()
    argument = KINDS[kind].argument if kind in KINDS else ""
    if arg is not None:
        if argument == "sensor":
            sensor, _, mode = arg.partition("/")
        elif argument == "pose":
            try:
                pose = tuple(float(v) for v in arg.split(","))
            except ValueError:
                raise FaultError(f"fault {spec!r}: the join pose is X,Y,YAW, got {arg!r}") from None
        else:
            raise FaultError(f"fault {spec!r}: {kind} takes no argument")
    elif argument == "sensor":
        raise FaultError(f"fault {spec!r}: a sensor fault needs sensor=UNIT/MODE (e.g. {robot}:sensor=rab/drop@{t:g})")
    return check(Fault(robot, kind, t, sensor, mode, pose), names)


def from_mappings(items, names, where: str = "faults") -> list[Fault]:
    """Faults from a YAML list of ``{robot, kind, t, sensor, mode, pose}`` mappings."""
    if not isinstance(items, list):
        raise FaultError(f"{where}: a list of faults ({{robot, kind, t}} mappings) expected")
    out = []
    for k, d in enumerate(items):
        if not isinstance(d, dict) or not {"robot", "kind", "t"} <= set(d):
            raise FaultError(f"{where}[{k}]: each fault needs robot, kind and t")
        unknown = set(d) - {"robot", "kind", "t", "sensor", "mode", "pose"}
        if unknown:
            raise FaultError(f"{where}[{k}]: unknown field(s) {', '.join(sorted(unknown))}")
        try:
            t = float(d["t"])
            pose = tuple(float(v) for v in d.get("pose") or ())
        except (TypeError, ValueError):
            raise FaultError(f"{where}[{k}]: t and pose must be numbers") from None
        out.append(check(Fault(str(d["robot"]), str(d["kind"]), t, str(d.get("sensor", "")),
                               str(d.get("mode", "")), pose), names))
    return out


def load_file(path, names) -> list[Fault]:
    from swarm_core.usage import read_yaml
    return from_mappings(read_yaml(path, FaultError, "--faults "), names, str(path))


def random_failures(names, rate_per_min: float, duration: float, seed: int) -> list[Fault]:
    """Seeded random ``stop`` failures: each robot fails at an exponentially distributed time of mean
    1 / rate (per minute), if that falls within the run."""
    if not (math.isfinite(rate_per_min) and rate_per_min >= 0):
        raise FaultError(f"--fail-rate must be a non-negative number per robot per minute, got {rate_per_min}")
    if rate_per_min == 0:
        return []
    rng = np.random.default_rng([seed, 0xFA17])
    times = rng.exponential(60.0 / rate_per_min, len(names))
    return [Fault(n, "stop", round(float(t), 1)) for n, t in zip(names, times) if t < duration]


def apply(world, fault: Fault) -> Kind:
    """Apply ``fault`` to ``world`` now (every loop does it through here); -> its kind."""
    kind = KINDS[fault.kind]
    kind.apply(world, fault)
    return kind


def joiners(faults) -> set:
    """Robots that join during the run: absent until their join."""
    return {f.robot for f in faults if KINDS[f.kind].agent == "join"}


def validate_schedule(faults) -> None:
    """Faults that cannot follow each other: a fault on a robot before it joins, two joins of one robot."""
    joins = {}
    for f in faults:
        if KINDS[f.kind].agent == "join":
            if f.robot in joins:
                raise FaultError(f"fault {f.describe()}: {f.robot} joins twice")
            joins[f.robot] = f.t
    for f in faults:
        if KINDS[f.kind].agent != "join" and f.robot in joins and f.t < joins[f.robot]:
            raise FaultError(f"fault {f.describe()}: {f.robot} only joins at t = {joins[f.robot]:g} s")


class Schedule:
    """The run's faults in time order; :meth:`due` hands out each once, in the tick it strikes."""

    def __init__(self, faults):
        self.pending = sorted(faults, key=lambda f: (f.t, f.robot, f.kind))
        validate_schedule(self.pending)

    def due(self, t: float) -> list[Fault]:
        out = []
        while self.pending and self.pending[0].t <= t + 1e-9:
            out.append(self.pending.pop(0))
        return out
