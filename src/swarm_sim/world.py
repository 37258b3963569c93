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

from swarm_core import footbot, invariants, support, transport
from swarm_core import sensors as sensor_units
from swarm_core.payload import Payload

from .config import GRAVITY, ConfigError, WorldConfig

_F = pymunk.batch.BodyFields
_ID = _F.BODY_ID
_ANGLE_VEL = _F.ANGLE | _F.VELOCITY | _F.ANGULAR_VELOCITY     # records [angle, vx, vy, w]
_POSE = _F.POSITION | _F.ANGLE                                 # records [angle, x, y]


def _grid_inside(payload: Payload, step: float) -> np.ndarray:
    """The centres of a square grid of ``step`` [m] over the payload's bounds that lie inside it (payload frame)."""
    x0, y0, x1, y1 = payload.polygon.bounds
    gx, gy = np.meshgrid(np.arange(x0 + step / 2, x1, step), np.arange(y0 + step / 2, y1, step))
    inside = shapely.contains_xy(payload.polygon, gx, gy)
    return np.column_stack([gx[inside], gy[inside]])


def plate_points(payload: Payload, n: int) -> np.ndarray:
    """About ``n`` points on a square grid inside the payload (payload frame): where a plate's ground friction acts
    (``friction_points``); at least one (the CoM)."""
    pts = _grid_inside(payload, math.sqrt(payload.area / max(n, 1)))
    return pts if len(pts) else np.asarray([payload.com], float)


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
        pts = _grid_inside(payload, max(x1 - x0, y1 - y0) / 80)
        r = np.hypot(pts[:, 0] - payload.com[0], pts[:, 1] - payload.com[1])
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
    forces: np.ndarray | None = None     # n: |force| of each robot on the payload over the last tick [N] (transport)
    gripped: np.ndarray | None = None    # n bool: its gripper holds the payload

    @property
    def com_error(self) -> float:
        return self.metrics.com_error if self.metrics else float("nan")

    @property
    def viable(self) -> bool:
        return bool(self.metrics.viable) if self.metrics else False


class World:
    def __init__(self, payload: Payload, names, poses, config: WorldConfig | None = None, absent=(), waypoints=()):
        """``absent``: robots not on the field until they join (:meth:`join`); ``poses`` holds where they
        join by default. ``waypoints``: the transport's goals after the first (``goal_x``, ``goal_y``): the goal
        beacon moves on to the next once the CoM is within :data:`swarm_core.transport.REACH` of the one it shows."""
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
        joints = [fr, tr]
        self._plate = None
        if cfg.friction_points > 0:
            # a plate on the ground (friction_points): at rest the joints hold it up to the static bounds; once it
            # slides, each substep their bounds are the force and torque of Coulomb friction at every point of the
            # plate against that point's own velocity (so a sliding payload turns under a torque far below the
            # static bound), and the joints (velocity-level, implicit) apply them without overshooting a stop
            pts = plate_points(payload, cfg.friction_points) - com
            if not math.isfinite(cfg.payload_friction_torque):     # the plate's own static torque bound
                friction_torque = tr.max_force = friction_force * float(np.hypot(pts[:, 0], pts[:, 1]).mean())
            self._plate = (pts, friction_force / len(pts), fr, tr, friction_force, friction_torque)
        space.add(*joints)
        self.friction = (friction_force, friction_torque)
        # transport (issue #28): the goal beacon, the grippers, the force each robot applies to the payload
        self.goal = sensor_units.range_and_bearing.goal_of(cfg)
        self.waypoints = [tuple(map(float, p)) for p in waypoints]
        if self.waypoints and self.goal is None:
            raise ConfigError("waypoints need a first goal (goal_x, goal_y)")
        self.goals = ([self.goal] if self.goal is not None else []) + self.waypoints   # the whole way
        self.gripped = np.zeros(self.n, bool)
        self._grips: dict = {}                 # robot index -> its gripper joint (pivot at its centre)
        self.forces = np.zeros(self.n)         # last tick: |force| of each robot on the payload [N]
        self._shape_of: dict = {}              # robot shape -> robot index (contact impulses)
        self.transport_t: float | None = None  # sim time the first gripper shut (the transport began)
        self._pose_at_transport = None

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
            self._shape_of[s] = len(self.bodies)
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
        """The robot's agent is gone: stop it and silence its range-and-bearing emitter (a gripper stays shut: a
        dead robot that held the payload is dragged along, its motors braking)."""
        i = self.index[name]
        self.failed[i] = True
        self._cmd[i] = 0.0

    def set_grip(self, name: str, closed: bool) -> None:
        """Close (or open) robot ``name``'s gripper. It closes only within ``contact_tolerance`` of the payload:
        a pivot at the robot's centre to the payload (the foot-bot's turret turns freely, so the robot still turns
        in place). While it grips, its wheels are a motor, not a velocity servo: forward force
        ``max_force * (v_cmd - v) / max_wheel_speed`` and the same against sideways slip, each bounded by
        ``max_force`` (a gripped robot moves with the payload; equal commands at equal speeds give equal forces)."""
        i = self.index[name]
        if closed and i not in self._grips and self.present[i] and not self.failed[i]:
            b = self.bodies[i]
            if self.rim_distances(np.array([[b.position.x, b.position.y, 0.0]]))[0] > self.config.contact_tolerance:
                return
            j = pymunk.PivotJoint(b, self.payload_body, (0.0, 0.0), self.payload_body.world_to_local(b.position))
            j.collide_bodies = False
            self.space.add(j)
            if self.transport_t is None:
                self.transport_t, self._pose_at_transport = self.t, self.payload_pose()
            self._grips[i] = j
            self._parts[i][3].max_force = 0.0
            self.gripped[i] = True
        elif not closed and i in self._grips:
            self._release(i)

    def _release(self, i: int) -> None:
        self.space.remove(self._grips.pop(i))
        self._parts[i][3].max_force = self.config.max_force
        self.gripped[i] = False

    def set_malicious(self, name: str, attack) -> None:
        """Robot ``name`` runs ``attack`` (:mod:`swarm_core.attacks`): never live; never a support unless it carries."""
        i = self.index[name]
        self.malicious[i] = True
        self.non_carriers[i] = not attack.carries

    # ---- what faults do (swarm_sim.faults.KINDS) ----------------------------------------------------------------
    def remove(self, name: str) -> None:
        """Take robot ``name`` off the field: it is no longer seen, heard or simulated."""
        i = self.index[name]
        if i in self._grips:
            self._release(i)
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
        gripped = [(k, self.bodies[here[k]]) for k in np.flatnonzero(self.gripped[here]).tolist()] \
            if self._grips else ()
        measure = self.goal is not None or bool(self._grips)
        if measure:
            impulse = np.zeros(self.n)
        for _ in range(self.config.substeps):
            buf = self._batch_get(_ANGLE_VEL)
            rec = np.frombuffer(buf.float_buf(), dtype=float).reshape(-1, 4)   # a view: edited in place
            a = rec[robot_rows, 0]
            rec[ctrl_rows, 1] = v * np.cos(a)
            rec[ctrl_rows, 2] = v * np.sin(a)
            rec[ctrl_rows, 3] = w
            pymunk.batch.set_space_bodies(self.space, _ANGLE_VEL, buf)
            if gripped:
                self._motors(gripped, rec[robot_rows], v)
            if self._plate is not None:
                self._plate_friction()
            self.space.step(dt)
            if measure:
                self._impulses(impulse)
        if measure:
            self.forces = impulse / self.config.period       # the mean force over the tick's substeps
        self.tick += 1
        if self.waypoints and math.dist(self.payload_world()[2], self.goal) <= transport.REACH:
            self.goal = self.waypoints.pop(0)                  # the beacon shows the next goal from the next tick
            self._geometry = None

    def _plate_friction(self) -> None:
        """The ground joints' bounds for this substep (``friction_points``): the static ones at rest, else the
        resultant force and torque about the CoM of each plate point's friction against its own velocity."""
        pts, f, fr, tr, force0, torque0 = self._plate
        b = self.payload_body
        (vx, vy), w, a = b.velocity, b.angular_velocity, b.angle
        ca, sa = math.cos(a), math.sin(a)
        rx, ry = pts[:, 0] * ca - pts[:, 1] * sa, pts[:, 0] * sa + pts[:, 1] * ca
        px, py = vx - w * ry, vy + w * rx                  # each point's velocity
        speed = np.hypot(px, py)
        if speed.max() < 1e-6:
            fr.max_force, tr.max_force = force0, torque0
            return
        k = f / np.maximum(speed, 1e-12)
        fx, fy = -(k * px), -(k * py)
        fr.max_force = math.hypot(fx.sum(), fy.sum())
        tr.max_force = abs(float((rx * fy - ry * fx).sum()))

    def _motors(self, gripped, rec, v) -> None:
        """A gripped robot's wheels as a motor (:meth:`set_grip`): its force this substep, from its velocity."""
        cfg = self.config
        gain, cap = cfg.max_force / cfg.max_wheel_speed, cfg.max_force
        cos, sin = math.cos, math.sin
        for k, body in gripped:
            a, vx, vy = rec[k, 0], rec[k, 1], rec[k, 2]
            ca, sa = cos(a), sin(a)
            fwd = min(cap, max(-cap, gain * (v[k] - (vx * ca + vy * sa))))
            lat = min(cap, max(-cap, -gain * (-vx * sa + vy * ca)))
            body.force = (fwd * ca - lat * sa, fwd * sa + lat * ca)

    def _impulses(self, acc: np.ndarray) -> None:
        """Add this substep's impulse of each robot on the payload (its gripper joint's, its contacts') to ``acc``."""
        for i, j in self._grips.items():
            acc[i] += j.impulse
        shape_of = self._shape_of

        def contact(arbiter):
            for s in arbiter.shapes:
                i = shape_of.get(s)
                if i is not None:
                    acc[i] += abs(arbiter.total_impulse)
        self.payload_body.each_arbiter(contact)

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
        """(CoM displacement [m], rotation [rad]) of the payload from tick 0 until now, or until the transport began
        (:mod:`swarm_core.invariants`: before transport nothing should move it)."""
        now = self.payload_pose() if self._pose_at_transport is None else self._pose_at_transport
        return invariants.drift(self.payload_pose0, now, self.payload.com)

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
            scene = sensor_units.Scene(self.names, poses, outline, poly, com, rim, ~self.failed, self.rab_data,
                                       self.goal)
            readings = {u.NAME: u.simulate(scene, self.config, self.rng) for u in self.units}
        else:
            scene = sensor_units.Scene([self.names[i] for i in here], poses[here], outline, poly, com, rim[here],
                                       ~self.failed[here], [self.rab_data[i] for i in here], self.goal)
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
                           invariants.live_viable(poses[live, :2], com), self.forces.copy(), self.gripped.copy())
