"""The simulated world: a pymunk space with a payload resting on the ground and differential-drive foot-bots.

Pure Python (no rclpy). ``World.step(commands)`` advances one tick; ``World.sense()`` returns every robot's sensor
readings; ``World.state()`` the ground truth with the support metrics of :mod:`swarm_core.support`.
Same payload, poses, seed and commands give bit-identical trajectories.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pymunk
import pymunk.autogeometry
import pymunk.batch
import shapely
from shapely import affinity

from swarm_core import footbot, invariants, support
from swarm_core import sensors as sensor_units
from swarm_core.payload import Payload

from .config import GRAVITY, ConfigError, WorldConfig

_F = pymunk.batch.BodyFields
_ID = _F.BODY_ID
_ANGLE_VEL = _F.ANGLE | _F.VELOCITY | _F.ANGULAR_VELOCITY     # records [angle, vx, vy, w]
_POSE = _F.POSITION | _F.ANGLE                                 # records [angle, x, y]


def payload_physics(payload: Payload, cfg) -> tuple[float, float, float]:
    """(mass [kg], ground friction force bound [N], torque bound [N m]) of the payload: the values of ``cfg``, or
    derived from its area (payload_density) and Coulomb friction (ground_friction) where they are NaN. The torque
    bound of a plate pressing evenly on the ground is mu m g times the mean distance of its area from the CoM."""
    mass = cfg.payload_mass if math.isfinite(cfg.payload_mass) else cfg.payload_density * payload.area
    weight = cfg.ground_friction * mass * GRAVITY
    force = cfg.payload_friction_force if math.isfinite(cfg.payload_friction_force) else weight
    if math.isfinite(cfg.payload_friction_torque):
        torque = cfg.payload_friction_torque
    else:
        x0, y0, x1, y1 = payload.polygon.bounds
        step = max(x1 - x0, y1 - y0) / 80
        gx, gy = np.meshgrid(np.arange(x0 + step / 2, x1, step), np.arange(y0 + step / 2, y1, step))
        inside = shapely.contains_xy(payload.polygon, gx, gy)
        r = np.hypot(gx[inside] - payload.com[0], gy[inside] - payload.com[1])
        torque = weight * float(r.mean()) if len(r) else weight * payload.size / 4
    for name, value in (("payload mass", mass), ("ground friction force", force), ("ground friction torque", torque)):
        if not (math.isfinite(value) and value > 0):
            raise ConfigError(f"{name} must be positive, got {value}")
    return float(mass), float(force), float(torque)




@dataclass
class Sensed:
    """All robots' sensor readings of one tick: ``readings[unit name][i]`` = robot i's reading of that unit."""
    t: float
    tick: int
    readings: dict

    @property
    def proximity(self) -> np.ndarray:
        """n x 24 ARGoS proximity readings in [0, 1]."""
        return np.array([r.intensities for r in self.readings["proximity"]]).reshape(-1, len(footbot.PROXIMITY_ANGLES))

    @property
    def distances(self) -> np.ndarray:
        """n x 24 rim-to-obstacle distances [m], inf = nothing within range."""
        return np.array([r.distances for r in self.readings["proximity"]]).reshape(-1, len(footbot.PROXIMITY_ANGLES))

    @property
    def rab(self) -> list:
        """Per robot: its range-and-bearing readings."""
        return self.readings["rab"]


@dataclass
class GroundTruth:
    t: float
    tick: int
    names: list
    poses: np.ndarray            # n x 3 (x, y, yaw) world frame
    contact: np.ndarray          # n bool
    failed: np.ndarray           # n bool
    payload_pose: np.ndarray     # (x, y, yaw) of the payload frame
    com: np.ndarray              # CoM in the world frame
    metrics: support.SupportMetrics | None
    load_shares: np.ndarray      # per robot, 0 when not in contact
    present: np.ndarray | None = None   # n bool: on the field (not removed, not waiting to join)
    live: np.ndarray | None = None      # n bool: on the field, not stopped, not malicious: each should carry
    live_com_error: float = float("nan")  # CoM error over every live robot, touching or not (invariants)
    live_viable: bool = False            # the CoM inside the hull of every live robot (the paper's viability)

    @property
    def com_error(self) -> float:
        return self.metrics.com_error if self.metrics else float("nan")

    @property
    def viable(self) -> bool:
        return bool(self.metrics.viable) if self.metrics else False


class World:
    def __init__(self, payload: Payload, names, poses, config: WorldConfig | None = None, absent=()):
        """``absent``: robots not on the field until they join (:meth:`join`); ``poses`` holds where they
        join by default."""
        self.config = cfg = config or WorldConfig()
        if cfg.period <= 0 or cfg.substeps < 1:
            raise ConfigError("period must be > 0 and substeps >= 1")
        self.payload = payload
        self.names = list(names)
        poses = np.asarray(poses, dtype=float)
        if len(poses) != len(self.names):
            raise ConfigError(f"{len(poses)} poses for {len(self.names)} robots")
        self.n = len(self.names)
        self.index = {name: i for i, name in enumerate(self.names)}
        self.rng = np.random.default_rng(cfg.seed)
        self.tick = 0
        self.failed = np.zeros(self.n, bool)       # stopped: no motors, no emitter (a fault, or its agent died)
        self.present = np.ones(self.n, bool)       # on the field (not removed, not waiting to join)
        self.sensor_faults: dict = {}              # (robot index, unit NAME) -> [mode, frozen reading]
        self.non_carriers = np.zeros(self.n, bool)  # malicious agents that push or drag: never counted as supports
        self.malicious = np.zeros(self.n, bool)     # every malicious agent: not live (SwarmState status MALICIOUS)
        self.rab_data = [b""] * self.n
        self._cmd = np.zeros((self.n, 2))
        self._geometry = None      # per-tick cache of _tick_geometry()
        self.units = [u for u in sensor_units.UNITS if u.enabled(cfg)]

        self._buffer = pymunk.batch.Buffer()
        self._row_cache = None
        self.space = space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        space.collision_slop = cfg.collision_slop
        static = space.static_body

        # payload: convex parts (pymunk's decomposition of a non-convex outline), CoM as given
        com = tuple(payload.com)
        parts = [payload.vertices.tolist()] if payload.is_convex else \
            pymunk.autogeometry.convex_decomposition([tuple(v) for v in payload.vertices] +
                                                     [tuple(payload.vertices[0])], 1e-4)
        area = sum(shapely.Polygon(p).area for p in parts)
        self.payload_mass, friction_force, friction_torque = payload_physics(payload, cfg)
        moment = sum(pymunk.moment_for_poly(self.payload_mass * shapely.Polygon(p).area / area, [tuple(q) for q in p],
                                            (-com[0], -com[1])) for p in parts)
        self.payload_body = body = pymunk.Body(self.payload_mass, moment)
        # the payload frame's origin stays at the world origin: pymunk keeps the body's centre of gravity in world
        # coordinates and moves the origin to it on the first step unless the position is set after it
        body.center_of_gravity = com
        body.position = (0.0, 0.0)
        shapes = [pymunk.Poly(body, [tuple(q) for q in p]) for p in parts]
        for s in shapes:
            s.friction, s.elasticity = cfg.payload_surface_friction, 0.0
        space.add(body, *shapes)
        fr = pymunk.PivotJoint(static, body, com, com)
        fr.max_bias, fr.max_force = 0.0, friction_force
        tr = pymunk.GearJoint(static, body, 0.0, 1.0)
        tr.max_bias, tr.max_force = 0.0, friction_torque
        self.friction = (friction_force, friction_torque)
        space.add(fr, tr)

        # foot-bots: a disc driven through velocity constraints to a kinematic control body (ARGoS dynamics2d)
        self.bodies, self.controls, self._parts = [], [], []
        unknown = set(absent) - set(self.names)
        if unknown:
            raise ConfigError(f"absent robots not in the run: {', '.join(sorted(unknown))}")
        for x, y, yaw in poses:
            b = pymunk.Body(footbot.MASS, pymunk.moment_for_circle(footbot.MASS, 0, footbot.RADIUS))
            b.position, b.angle = (x, y), yaw
            s = pymunk.Circle(b, footbot.RADIUS)
            s.friction, s.elasticity = cfg.robot_surface_friction, 0.0
            c = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            c.position, c.angle = b.position, yaw
            piv = pymunk.PivotJoint(c, b, (0, 0), (0, 0))
            piv.max_bias, piv.max_force = 0.0, cfg.max_force
            gear = pymunk.GearJoint(c, b, 0.0, 1.0)
            gear.max_bias, gear.max_force = 0.0, cfg.max_torque
            self.bodies.append(b)
            self.controls.append(c)
            self._parts.append((b, s, c, piv, gear))
            if self.names[len(self.bodies) - 1] in absent:
                self.present[len(self.bodies) - 1] = False
            else:
                space.add(b, s, c, piv, gear)
        self.payload_pose0 = self.payload_pose()

    # ---- commands ---------------------------------------------------------------------------------------------
    def set_command(self, name: str, linear: float, angular: float) -> None:
        """Body twist (m/s, rad/s); clamped to the wheel speed limit keeping the turning radius."""
        i = self.index[name]
        if self.failed[i] or not (math.isfinite(linear) and math.isfinite(angular)):
            linear, angular = 0.0, 0.0
        left, right = footbot.clamp_wheels(*footbot.twist_to_wheels(linear, angular), self.config.max_wheel_speed)
        self._cmd[i] = footbot.wheels_to_twist(left, right)

    def set_rab_data(self, name: str, data: bytes) -> None:
        self.rab_data[self.index[name]] = bytes(data[:footbot.RAB_DATA_SIZE])

    def set_failed(self, name: str) -> None:
        """The robot's agent is gone: stop it and silence its range-and-bearing emitter."""
        i = self.index[name]
        self.failed[i] = True
        self._cmd[i] = 0.0

    def set_malicious(self, name: str, attack) -> None:
        """Robot ``name`` runs ``attack`` (:mod:`swarm_core.attacks`): never live; never a support unless it carries."""
        i = self.index[name]
        self.malicious[i] = True
        self.non_carriers[i] = not attack.carries

    # ---- what faults do (swarm_sim.faults.KINDS) ----------------------------------------------------------------
    def remove(self, name: str) -> None:
        """Take robot ``name`` off the field: it is no longer seen, heard or simulated."""
        i = self.index[name]
        if self.present[i]:
            self.space.remove(*self._parts[i])
            self.present[i] = False
        self._geometry = self._row_cache = None

    def join(self, name: str, pose=None) -> None:
        """Robot ``name``, absent so far, enters at ``pose`` (x, y, yaw; None: its initial pose)."""
        i = self.index[name]
        if not self.present[i]:
            b, c = self.bodies[i], self.controls[i]
            if pose:
                b.position, b.angle = pose[:2], pose[2]
                c.position, c.angle = b.position, b.angle
            self.space.add(*self._parts[i])
            self.present[i] = True
        self._geometry = self._row_cache = None

    def set_sensor_fault(self, name: str, sensor: str, mode: str) -> None:
        """Sensor unit ``sensor`` of robot ``name`` reads nothing (``drop``) or its reading of now (``freeze``)."""
        self.sensor_faults[(self.index[name], sensor)] = [mode, None]
        self._geometry = None

    # ---- time -------------------------------------------------------------------------------------------------
    @property
    def t(self) -> float:
        return self.tick * self.config.period

    def step(self, commands: dict | None = None) -> None:
        """Apply ``commands`` ({name: (linear, angular)}, others keep their last command) and advance one tick."""
        for name, (v, w) in (commands or {}).items():
            self.set_command(name, v, w)
        dt = self.config.period / self.config.substeps
        # The drive joints (anchors at both bodies' centres, max_bias 0) constrain velocities only, so the control
        # body's pose never matters: per substep only its velocity follows the robot's heading.
        # pymunk.batch reads every body's heading and writes every body's velocity in one call per substep
        # (per-body property access cost 2N Python calls per substep); the other bodies' angles and velocities
        # are written back as read.
        here, robot_rows, ctrl_rows = self._rows()
        v, w = self._cmd[here, 0], self._cmd[here, 1]
        for _ in range(self.config.substeps):
            buf = self._batch_get(_ANGLE_VEL)
            rec = np.frombuffer(buf.float_buf(), dtype=float).reshape(-1, 4)   # a view: edited in place
            a = rec[robot_rows, 0]
            rec[ctrl_rows, 1] = v * np.cos(a)
            rec[ctrl_rows, 2] = v * np.sin(a)
            rec[ctrl_rows, 3] = w
            pymunk.batch.set_space_bodies(self.space, _ANGLE_VEL, buf)
            self.space.step(dt)
        self.tick += 1

    def _rows(self):
        """(robots on the field, their bodies' rows, their control bodies' rows) in pymunk.batch's records: the
        space's order, which changes only when a body enters or leaves (faults), so it is kept until then."""
        key = self.present.tobytes()           # (remove() and join() drop it too: a body re-added goes last)
        if self._row_cache is None or self._row_cache[0] != key:
            ids = np.frombuffer(self._batch_get(_ID).int_buf(), dtype=np.uintp).tolist()
            row = dict(zip(ids, range(len(ids))))
            here = np.flatnonzero(self.present)
            self._row_cache = (key, here, np.array([row[self.bodies[i].id] for i in here], dtype=np.intp),
                               np.array([row[self.controls[i].id] for i in here], dtype=np.intp))
        return self._row_cache[1:]

    def _batch_get(self, fields) -> pymunk.batch.Buffer:
        """Every body's ``fields``, in the space's own order, into the one reused buffer."""
        buf = self._buffer
        buf.clear()
        pymunk.batch.get_space_bodies(self.space, fields, buf)
        return buf

    # ---- readings ---------------------------------------------------------------------------------------------
    def poses(self) -> np.ndarray:
        """n x 3 (x, y, yaw in [-pi, pi]), read in one pymunk.batch call (a robot off the field: where it was)."""
        here, rows, _ = self._rows()
        out = np.empty((self.n, 3))
        if len(here) < self.n:
            out[:] = [(b.position.x, b.position.y, b.angle) for b in self.bodies]
        rec = np.frombuffer(self._batch_get(_POSE).float_buf(), dtype=float).reshape(-1, 3)
        out[here] = rec[rows][:, [1, 2, 0]]
        sin, cos, atan2 = math.sin, math.cos, math.atan2          # (libm's, as before: numpy's differ in the last bit)
        out[:, 2] = [atan2(sin(a), cos(a)) for a in out[:, 2].tolist()]
        return out

    def payload_pose(self) -> np.ndarray:
        b = self.payload_body
        return np.array([b.position.x, b.position.y, b.angle])

    def payload_drift(self) -> tuple[float, float]:
        """(CoM displacement [m], rotation [rad]) of the payload since tick 0 (:mod:`swarm_core.invariants`)."""
        return invariants.drift(self.payload_pose0, self.payload_pose(), self.payload.com)

    def payload_world(self):
        """(outline vertices in the world frame, shapely polygon in the world frame, CoM in the world frame)."""
        x, y, a = self.payload_pose()
        ca, sa = math.cos(a), math.sin(a)
        v = self.payload.vertices @ np.array([[ca, sa], [-sa, ca]]) + (x, y)
        com = np.array([ca * self.payload.com[0] - sa * self.payload.com[1] + x,
                        sa * self.payload.com[0] + ca * self.payload.com[1] + y])
        poly = affinity.translate(affinity.rotate(self.payload.polygon, a, origin=(0, 0), use_radians=True), x, y)
        return v, poly, com

    def rim_distances(self, poses=None, poly=None) -> np.ndarray:
        """Distance from each robot's rim to the payload [m] (negative when overlapping)."""
        poses = self.poses() if poses is None else poses
        poly = self.payload_world()[1] if poly is None else poly
        return shapely.distance(poly, shapely.points(poses[:, :2])) - footbot.RADIUS

    def _tick_geometry(self):
        """(poses, payload outline, polygon and CoM in the world frame, rim distances) of the current tick, computed
        once per tick for both :meth:`sense` and :meth:`state`."""
        if self._geometry is None or self._geometry[0] != self.tick:     # the poses change only in step()
            poses = self.poses()
            outline, poly, com = self.payload_world()
            self._geometry = (self.tick, poses, outline, poly, com, self.rim_distances(poses, poly))
        return self._geometry[1:]

    def sense(self) -> Sensed:
        """Every enabled sensor unit's readings for every robot, in the order of ``swarm_core.sensors.UNITS``; None
        for a robot not on the field. Robots off the field are neither seen nor heard; a sensor fault replaces that
        robot's reading (nothing, or the reading of the tick it struck)."""
        poses, outline, poly, com, rim = self._tick_geometry()
        here = np.flatnonzero(self.present)
        if len(here) == self.n:
            scene = sensor_units.Scene(self.names, poses, outline, poly, com, rim, ~self.failed, self.rab_data)
            readings = {u.NAME: u.simulate(scene, self.config, self.rng) for u in self.units}
        else:
            scene = sensor_units.Scene([self.names[i] for i in here], poses[here], outline, poly, com, rim[here],
                                       ~self.failed[here], [self.rab_data[i] for i in here])
            readings = {}
            for u in self.units:
                full = [None] * self.n
                for i, r in zip(here, u.simulate(scene, self.config, self.rng)):
                    full[i] = r
                readings[u.NAME] = full
        for (i, unit), fault in self.sensor_faults.items():
            if unit in readings and readings[unit][i] is not None:
                if fault[0] == "drop":
                    readings[unit][i] = sensor_units.BY_NAME[unit].dropped(self.config)
                else:
                    fault[1] = readings[unit][i] if fault[1] is None else fault[1]
                    readings[unit][i] = fault[1]
        return Sensed(self.t, self.tick, readings)

    def state(self) -> GroundTruth:
        poses, _, _, com, rim = self._tick_geometry()
        live = self.present & ~self.failed & ~self.malicious      # = status ACTIVE: each of them should carry
        contact = (rim <= self.config.contact_tolerance) & self.present & ~self.failed & ~self.non_carriers
        shares = np.zeros(self.n)
        metrics = None
        if contact.any():
            metrics = support.evaluate(poses[contact, :2], com)
            shares[contact] = metrics.load_shares
        return GroundTruth(self.t, self.tick, self.names, poses, contact, self.failed.copy(), self.payload_pose(),
                           com, metrics, shares, self.present.copy(), live,
                           invariants.live_com_error(poses[live, :2], com),
                           invariants.live_viable(poses[live, :2], com))
