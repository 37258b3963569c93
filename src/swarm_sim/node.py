"""ROS 2 node of the simulator: a thin adapter between :class:`swarm_sim.world.World` and the graph.

Per robot (namespace ``/<robot>``): publishes every enabled sensor unit of :mod:`swarm_core.sensors` (``proximity``:
sensor_msgs/LaserScan, ``rab``: swarm_msgs/RangeAndBearing, ``odom``: nav_msgs/Odometry with ``publish_odom``);
subscribes the actuator units of :mod:`swarm_core.actuators`: ``actuation`` (swarm_msgs/Actuation, what an agent
sends once per tick) and, for a foreign controller, ``cmd_vel`` (geometry_msgs/TwistStamped, with an optional
``rab_data``: swarm_msgs/RabData) in realtime mode and for the robots listed in ``external``. Global: ``/clock``,
``/swarm/state`` (swarm_msgs/SwarmState), and the latched
``/payload/polygon`` (geometry_msgs/PolygonStamped) and ``/payload/com`` (geometry_msgs/PointStamped). For viewers:
``/tf`` (tf2_msgs/TFMessage: world -> <robot>/base_link and world -> payload, every tick), the latched ``/tf_static``
(payload -> payload/com) and ``/swarm/markers`` (visualization_msgs/MarkerArray, the scene of :mod:`swarm_sim.scene`,
robots coloured by the state their agents report on ``/swarm/status``).
"""
from __future__ import annotations

import math
import sys
import time

import numpy as np
import rclpy
from geometry_msgs.msg import Point32, PointStamped, PolygonStamped
from rclpy.node import Node
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from swarm_msgs.msg import AgentStatus, PayloadForces, SwarmEvent, SwarmState
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

from swarm_core import actuators, bundles, cdr, invariants, transport
from swarm_core.payload import PayloadError
from swarm_core.units import stamp_to_s
from swarm_ros_util import (
    LATCHED,
    RECORDED_TOPIC,
    RELIABLE,
    Outlet,
    ParameterError,
    declare_table,
    fail,
    make_executor,
    parameter_help,
    publish_parameters,
    run_nodes,
    subscribe,
    tick_of,
    to_time_msg,
)
from swarm_ros_util.bundle import BundleLink, split_topic

from . import loop, parameters, scene
from .config import ConfigError
from .lockstep import AGENT, EXTERNAL, Barrier, RecorderGate
from .placement import PlacementError
from .setup import RunSetup, SetupError

WORLD_FIELDS = parameters.WORLD


class SimNode(Node):
    def __init__(self, **kw):
        super().__init__("swarm_sim", **kw)
        self.params = declare_table(self, parameters.table())
        g = self.params.__getitem__
        try:
            run = RunSetup.from_parameters(g, WORLD_FIELDS)
        except SetupError as exc:
            raise ParameterError(str(exc)) from None
        self.faults = run.schedule()
        self.world = run.world()
        names, payload, cfg, absent = run.names, run.payload, run.config, run.absent
        self.names = names
        self.mode = g("mode")
        if self.mode not in ("lockstep", "realtime"):
            raise ParameterError(f"mode must be lockstep or realtime, got {self.mode!r}")
        self.duration = g("duration")
        self.resend_period = g("resend_period")
        self.rate_factor = g("rate_factor")
        self.executor_kind = g("executor")
        if self.executor_kind not in ("events", "single"):
            raise ParameterError(f"executor must be events or single, got {self.executor_kind!r}")
        if self.rate_factor <= 0:
            raise ParameterError(f"rate_factor must be positive, got {self.rate_factor}")
        raw = self.raw_io = g("raw_io")
        self.min_subscribers = g("min_subscribers")
        self.state_subscribers = g("state_subscribers")
        self.wait_for_readers = [n for n in g("wait_for_readers") if n]
        self.wait_for_viewers = [n for n in g("wait_for_viewers") if n]
        self.report_file = g("report_file")
        self.startup_grace = g("startup_grace")
        # wall seconds of the lockstep loop's sections (the report): physics and readings, publishing the readings,
        # the ground truth (/swarm/state, built while the agents already work), waiting for the answers
        self.timing = {"physics_sensors": 0.0, "publish": 0.0, "state": 0.0, "wait": 0.0}
        self.late_ticks = 0               # realtime: ticks that could not keep to the wall clock
        self.resends = 0                  # lockstep: waits that ran out resend_period (stalls)
        self._rab_readings = [0, 0]       # readings published, robot-ticks (for the benchmark's messaging floor)
        self.malicious = {n: a.name for n, a in run.malicious.items()}
        external = run.external
        self.barrier = Barrier(names, g("agent_timeout"), g("startup_timeout"), absent=set(absent), external=external)
        if g("recorder_window") < 0 or g("recorder_timeout") <= 0:
            raise ParameterError("recorder_window must be >= 0 and recorder_timeout positive")
        self.recorder = RecorderGate(g("recorder_window"), g("recorder_timeout"))
        self.recorder_wait = [0, 0.0]     # lockstep: ticks held back for a recorder, wall seconds spent so
        self._future: Future | None = None
        self._rec_future: Future | None = None
        self._data_tick = {}
        self._grip_tick = {}
        self._drift_flagged = False

        self.clock_pub = self.create_publisher(Clock, "/clock", RELIABLE)
        self.state_pub = self.create_publisher(SwarmState, "/swarm/state", RELIABLE)
        self.poly_pub = self.create_publisher(PolygonStamped, "/payload/polygon", LATCHED)
        self.com_pub = self.create_publisher(PointStamped, "/payload/com", LATCHED)
        # every enabled sensor unit: one outlet per robot; every actuator unit: one subscription per robot
        self.units = self.world.units
        self.outlets = {(u.NAME, n): Outlet(self, u, f"/{n}/{u.NAME}", raw) for n in names for u in self.units}
        # lockstep bundles: one per agent process and direction (swarm_core.bundles); their robots' own topics are
        # published only while someone else reads them
        try:
            groups = bundles.parse_groups(g("bundles"), names) if self.mode == "lockstep" else {}
        except ValueError as exc:
            raise ParameterError(str(exc)) from None
        if set(external) & {r for m in groups.values() for r in m}:
            raise ParameterError("bundles: an external robot answers on its own cmd_vel, it cannot be in a bundle")
        self.group_of = {r: grp for grp, members in groups.items() for r in members}
        self.links = {grp: BundleLink(self, grp, bundles.readings_topic(grp), bundles.answers_topic(grp),
                                      self._on_packet, lambda g=grp: self._hello.add(g)) for grp in groups}
        self._hello: set = set()          # groups whose agent process said its answers' readers have matched
        # what each actuator unit's value does here: an agent's actuation, a foreign controller's wheels and emitter
        on = {actuators.actuation: self._on_actuation, actuators.wheels: self._on_cmd,
              actuators.rab_emitter: self._on_data}
        for name in names:
            units = () if name in external or name in self.group_of else actuators.UNITS
            if name in external or self.mode == "realtime":
                units += actuators.FOREIGN_UNITS
            for u in units:
                subscribe(self, u, f"/{name}/{u.NAME}", lambda stamp, value, n=name, f=on[u]: f(n, stamp, value), raw)
        # for viewers: transforms, the scene, the agents' states (colours)
        self.publish_tf = g("publish_tf")
        self.markers_period = g("markers_period")
        self.markers_wall_rate = g("markers_wall_rate")
        slots = [v for v in g("slots") if not math.isnan(v)]
        if len(slots) % 2:
            raise ParameterError(f"parameter 'slots' must be [x0, y0, x1, y1, ...], got {len(slots)} numbers")
        self.slots = np.asarray(slots, float).reshape(-1, 2)
        self._next_scene = 0.0
        self._next_scene_wall = 0.0
        self._agent_states: dict[str, str] = {}
        self.events_pub = self.create_publisher(SwarmEvent, "/swarm/events", RELIABLE)
        # transport (a goal set): every robot's force on the payload, every tick; the CoM's way for the scene
        self.forces_pub = self.create_publisher(PayloadForces, "/swarm/forces", RELIABLE) \
            if self.world.goal is not None else None
        self._path: list = []
        self._weak = transport.too_weak(self.world)     # said in the log now and on /swarm/events at tick 0
        if self._weak:
            self.get_logger().warning(self._weak)
        self.tf_pub = self.create_publisher(TFMessage, "/tf", RELIABLE)
        self.tf_static_pub = self.create_publisher(TFMessage, "/tf_static", LATCHED)
        self.markers_pub = self.create_publisher(MarkerArray, "/swarm/markers", RELIABLE)
        self.create_subscription(AgentStatus, "/swarm/status", self._on_status, RELIABLE)
        self.create_subscription(Clock, RECORDED_TOPIC, self._on_recorded, RELIABLE)
        self._publish_payload()
        self._params_pub = publish_parameters(self)
        self.get_logger().info(
            f"{len(names)} robots around '{payload.name}' ({self.mode}, {1 / cfg.period:g} Hz, seed {cfg.seed})")

    # ---- inputs -----------------------------------------------------------------------------------------------
    def _on_actuation(self, name, stamp, value):
        """An agent's answer: wheels, broadcast and gripper of one tick."""
        v, w, data, gripper = value
        if self.mode == "realtime":
            self.world.set_command(name, v, w)
            self.world.set_rab_data(name, data)
            self.world.set_grip(name, gripper)
            return
        k = tick_of(stamp_to_s(*stamp), self.world.config.period)
        if self.barrier.answer(name, AGENT, k, time.monotonic()):
            self.world.set_command(name, v, w)
            # the bytes take effect for the next tick's readings: same for every robot, whatever the arrival order
            self._data_tick[name] = data
            self._grip_tick[name] = gripper
            self._check_complete()

    def _on_packet(self, topic, type_name, data):
        """One robot's answer out of its agent process's bundle: the bytes of its actuation message."""
        robot, unit = split_topic(topic)
        if unit != actuators.actuation.NAME or self.group_of.get(robot) is None:
            return
        try:
            stamp, value = actuators.actuation.decode(data)
        except cdr.CdrError as exc:
            self.get_logger().warning(f"{topic} in a bundle: dropped a malformed actuation ({exc})",
                                      throttle_duration_sec=5.0)
            return
        self._on_actuation(robot, stamp, value)

    def _on_cmd(self, name, stamp, twist):
        """A foreign controller's TwistStamped: in realtime the latest holds; in lockstep (an ``external`` robot)
        the one stamped with the current tick is its answer."""
        v, w = twist
        if self.mode == "realtime":
            self.world.set_command(name, v, w)
            return
        k = tick_of(stamp_to_s(*stamp), self.world.config.period)
        if self.barrier.answer(name, EXTERNAL, k, time.monotonic()):
            self.world.set_command(name, v, w)
            self._check_complete()

    def _on_data(self, name, stamp, data):
        """A foreign controller's broadcast (optional, never waited for): from the next tick on."""
        if self.mode == "realtime":
            self.world.set_rab_data(name, data)
        else:
            self._data_tick[name] = data

    def _on_status(self, m):
        self._agent_states[m.robot] = m.state_name

    def _on_recorded(self, m):
        self.recorder.report(tick_of(stamp_to_s(m.clock.sec, m.clock.nanosec), self.world.config.period),
                             time.monotonic())
        f = self._rec_future
        if f is not None and not f.done():
            f.set_result(True)

    def _hold_for_recorder(self, executor, tick: int, window: int | None = None):
        """Lockstep: wait while the recorder is more than its window behind ``tick`` (``window`` 0: until it has
        written ``tick``); go on without it, once and said in the log, when it is silent or gone."""
        gate = self.recorder
        if not gate.blocks(tick, time.monotonic(), window):
            return
        start = time.monotonic()
        self.recorder_wait[0] += 1
        while rclpy.ok() and gate.blocks(tick, time.monotonic(), window):
            self._rec_future = Future()
            executor.spin_until_future_complete(self._rec_future, timeout_sec=self.resend_period)
            self._rec_future = None
            if not gate.blocks(tick, time.monotonic(), window):
                break
            self.get_logger().info(f"holding tick {tick} for the recorder (it has written up to tick "
                                   f"{gate.recorded})", throttle_duration_sec=10.0)
            if self.count_publishers(RECORDED_TOPIC) == 0:
                gate.give_up(f"the recorder left the graph (it wrote up to tick {gate.recorded})")
            if gate.given_up or gate.expired(time.monotonic()):
                self.get_logger().warning(f"not waiting for the recorder any more at tick {tick}: {gate.given_up}; "
                                          "the bag may miss ticks")
                break
        self.recorder_wait[1] += time.monotonic() - start

    def _check_complete(self):
        if self._future is not None and not self._future.done() and self.barrier.complete():
            self._future.set_result(True)

    # ---- outputs ----------------------------------------------------------------------------------------------
    def _publish_payload(self):
        poly = PolygonStamped()
        poly.header.frame_id = "payload"
        poly.polygon.points = [Point32(x=float(x), y=float(y)) for x, y in self.world.payload.vertices]
        com = PointStamped()
        com.header.frame_id = "payload"
        com.point.x, com.point.y = map(float, self.world.payload.com)
        self.poly_pub.publish(poly)
        self.com_pub.publish(com)
        if self.publish_tf:
            self.tf_static_pub.publish(cdr.encode_tf_message(scene.static_transforms((0, 0), self.world.payload.com)))

    def _publish_tick(self, sensed, only=None):
        """Publish tick k: /clock, every live robot's sensors, then /swarm/state. The ground-truth state goes last, so
        that its metrics are computed while the agents already work on their readings."""
        stamp = to_time_msg(sensed.t)
        raw_stamp = (stamp.sec, stamp.nanosec)
        if only is None:
            self.clock_pub.publish(Clock(clock=stamp))
        packets = {grp: [] for grp in self.links}
        send = [not self.world.failed[i] and self.world.present[i] and (only is None or name in only)
                for i, name in enumerate(self.names)]
        # a unit that encodes a tick's readings in one pass (range-and-bearing: numpy, no step per reading)
        encoded = {u.NAME: u.encode_many(raw_stamp, self.names, [r if ok else None for r, ok in
                                                                 zip(sensed.readings[u.NAME], send)])
                   for u in self.units if hasattr(u, "encode_many") and (self.raw_io or self.links)}
        for i, name in enumerate(self.names):
            if not send[i]:
                continue
            grp = self.group_of.get(name)
            for u in self.units:
                outlet = self.outlets[(u.NAME, name)]
                if grp is None and not self.raw_io:
                    outlet.publish(raw_stamp, name, sensed.readings[u.NAME][i])
                    continue
                got = encoded.get(u.NAME)
                data = got[i] if got is not None else u.encode(raw_stamp, name, sensed.readings[u.NAME][i])
                if grp is None:
                    outlet.publisher.publish(data)
                    continue
                packets[grp].append((outlet.topic, u.MSG_TYPE, data))
                if outlet.get_subscription_count():         # a viewer, a foreign node: its own topic too
                    outlet.publisher.publish(data)
        for grp, link in self.links.items():
            link.send(raw_stamp, packets[grp])
        if only is None:
            c = time.perf_counter()
            self._publish_state(stamp)
            self.timing["state"] += time.perf_counter() - c

    def _publish_state(self, stamp):
        g = self.world.state()
        status = [SwarmState.ABSENT if not p and n in self.barrier.absent else SwarmState.REMOVED if not p else
                  SwarmState.FAILED if f else SwarmState.MALICIOUS if n in self.malicious else SwarmState.ACTIVE
                  for n, p, f in zip(g.names, g.present, g.failed)]
        moved, turned = self.world.payload_drift()
        # serialized here (swarm_core.cdr): the rclpy message objects cost more than the metrics in it
        self.state_pub.publish(cdr.encode_swarm_state(
            (stamp.sec, stamp.nanosec), "world", g.tick, g.names, g.poses, g.contact, g.failed, status,
            g.payload_pose, g.com, float(g.com_error), bool(g.viable),
            float(g.metrics.stability_margin) if g.metrics else float("nan"), g.load_shares,
            float(g.live_com_error), bool(g.live_viable), float(moved)))
        self.last_state = g
        if self.forces_pub is not None:
            self._publish_forces(stamp, g)
            if self._weak and g.tick == 0:
                self._event("payload", "transport_too_weak", self._weak)
        if not self._drift_flagged and invariants.drift_exceeded(moved, turned):
            self._drift_flagged = True        # nothing should move the payload before transport: say so, loudly
            why = (f"the payload moved {moved * 1000:.1f} mm and turned {math.degrees(turned):.1f} deg since tick 0 "
                   f"(limits {invariants.DRIFT_LIMIT * 1000:.0f} mm, {math.degrees(invariants.DRIFT_ANGLE_LIMIT):.1f}"
                   " deg): something pushes it harder than its ground friction, or the physics is wrong")
            self.get_logger().error(why)
            self._event("payload", "payload_moved", why)
        # the viewers' topics are built only while someone reads them (a bag, Foxglove, RViz): the scene alone cost
        # about a tenth of a 10-robot tick (profiled)
        if self.publish_tf and self.tf_pub.get_subscription_count():
            self.tf_pub.publish(cdr.encode_tf_message(scene.tf_transforms((stamp.sec, stamp.nanosec), g.names,
                                                                          g.poses, g.payload_pose)))
        if self._scene_due(g.t) and self.markers_pub.get_subscription_count():
            self.markers_pub.publish(self._scene(stamp, g))

    def _publish_forces(self, stamp, g) -> None:
        m = PayloadForces()
        m.header.stamp, m.header.frame_id = stamp, "world"
        m.robots = list(g.names)
        m.force = [float(f) for f in g.forces]
        m.share = [float(x) for x in transport.shares(g.forces)]
        m.gripped = [bool(x) for x in g.gripped]
        m.goal.x, m.goal.y = map(float, self.world.goal)
        self.forces_pub.publish(m)
        if not self._path or math.dist(self._path[-1], g.com[:2]) >= 0.01:
            self._path.append((float(g.com[0]), float(g.com[1])))

    def _scene_due(self, t: float) -> bool:
        """Every markers_period of sim time (every tick at 0); in realtime, at most markers_wall_rate per second."""
        if self.markers_period < 0 or t < self._next_scene - 1e-9:
            return False
        now = time.monotonic()
        if self.mode == "realtime" and self.markers_wall_rate > 0:
            if now < self._next_scene_wall:
                return False
            self._next_scene_wall = now + 1.0 / self.markers_wall_rate
        self._next_scene = t + self.markers_period
        return True

    def _scene(self, stamp, g) -> bytes:
        """This tick's MarkerArray, serialized (swarm_core.cdr: rclpy's message objects cost 3x the physics)."""
        px, py, pa = g.payload_pose
        c, s = math.cos(pa), math.sin(pa)
        outline = self.world.payload.vertices @ np.array([[c, s], [-s, c]]) + (px, py)
        specs = scene.markers(g.names, g.poses, g.contact, g.failed, outline, g.com, self._agent_states, self.slots,
                              g.present, self.world.goal, self._path)
        return cdr.encode_marker_array((stamp.sec, stamp.nanosec), scene.WORLD, scene.wire(specs))

    # ---- loops ------------------------------------------------------------------------------------------------
    def _finished(self) -> bool:
        return self.duration > 0 and self.world.t >= self.duration - 1e-9

    def _fail(self, name, reason):
        self.barrier.fail(name, reason)
        self.world.set_failed(name)
        self.get_logger().warning(f"robot {name} failed: {reason}; it is stopped and the run goes on")
        self._event(name, "agent_failure", reason)

    def _event(self, robot: str, kind: str, detail: str):
        e = SwarmEvent()
        e.header.stamp, e.header.frame_id = to_time_msg(self.world.t), "world"
        e.tick, e.robot, e.kind, e.detail = self.world.tick, robot, kind, detail
        self.events_pub.publish(e)

    def _struck(self, f, kind):
        """A fault has struck (the tick loop applied it to the world): the barrier, the log and /swarm/events."""
        if kind.agent == "fail":
            self.barrier.fail(f.robot, f"fault: {f.kind}")
        elif kind.agent == "join":
            self.barrier.join(f.robot, time.monotonic())
        self.get_logger().info(f"fault: {f.describe()}")
        self._event(f.robot, f.kind, f.describe())

    def _missing(self, n) -> str:
        """What robot ``n`` still lacks before tick 0 ('' when nothing): its agent, or enough readers.

        Our agents read every sensor topic of their robot, so each must have ``min_subscribers`` readers (the agent,
        and the recorder when one records). A robot in ``external`` is driven by a controller we know nothing of
        but its ``cmd_vel`` publisher: it may read one sensor, or none (a teleop), and it may subscribe late (the
        readings of a tick are resent until it answers). For it the simulator waits for that publisher, and for the
        other readers (the recorder) of every sensor topic, not for the controller's own subscriptions."""
        external = n in self.barrier.external
        k = self.min_subscribers - (1 if external else 0)
        acts = [self._answer_topic(n)]
        if self.count_publishers(acts[0]) == 0:
            return "no agent appeared" if not external else f"nobody publishes {acts[0]}"
        grp = self.group_of.get(n)
        if grp is not None:          # its agent process reads the group's readings, the recorder both bundles
            t = bundles.readings_topic(grp)
            short = [f"{t} has {c} of {k} readers" for c in [self.links[grp].publisher.get_subscription_count()]
                     if c < k]
            short += [f"{acts[0]} has {c} of {k - 1} readers" for c in [self.count_subscribers(acts[0]) - 1]
                      if c < k - 1]
            if grp not in self._hello:      # (swarm_agent.node.BundleHub: its readers have matched its publisher)
                short.append(f"{acts[0]}: its agent process has not said hello (its readers are not matched yet)")
            return "; ".join(short)
        counts = {f"/{n}/{u.NAME}": self.outlets[(u.NAME, n)].get_subscription_count() for u in self.units}
        if external and self.wait_for_readers:     # count the named readers (the recorder), not the controller
            counts = {t: len({i.node_name for i in self.get_subscriptions_info_by_topic(t)}
                             & set(self.wait_for_readers)) for t in counts}
        need = {t: k for t in counts}
        for t in acts:                          # readers of the agent's topics other than the simulator itself
            counts[t], need[t] = self.count_subscribers(t) - 1, k - 1
        short = [f"{t} has {c} of {need[t]} readers" for t, c in counts.items() if c < need[t]]
        return "; ".join(short)

    def _answer_topic(self, n: str) -> str:
        if n in self.group_of:
            return bundles.answers_topic(self.group_of[n])
        unit = actuators.wheels if n in self.barrier.external else actuators.actuation
        return f"/{n}/{unit.NAME}"

    def _run_topics(self) -> list:
        """This node's run-wide topics a viewer draws from (the scene, ground truth, the payload, the events)."""
        topics = ["/swarm/state", "/swarm/events", "/payload/polygon", "/payload/com"]
        return topics + (["/tf", "/tf_static"] if self.publish_tf else []) + (["/swarm/markers"]
                                                                              if self.markers_period >= 0 else [])

    def _readers_missing(self) -> list:
        """(topic, node) pairs of ``wait_for_readers`` not yet subscribed to a topic this node publishes, and of
        ``wait_for_viewers`` not yet subscribed to a scene topic (the run-wide ones and every robot's scan). (A
        reader that has seen this node's publisher can still be unknown to it: what it publishes meanwhile is
        lost, so the wait is on this side's view.)"""
        wanted = []
        if self.wait_for_readers:
            topics = ["/clock", *self._run_topics()] + (["/swarm/forces"] if self.forces_pub is not None else [])
            topics += [f"/{n}/{u.NAME}" for n in self.names for u in self.units if n not in self.group_of]
            topics += [t for grp in self.links for t in (bundles.readings_topic(grp), bundles.answers_topic(grp))]
            wanted += [(t, self.wait_for_readers) for t in topics]
        if self.wait_for_viewers:
            scans = [f"/{n}/proximity" for n in self.names if ("proximity", n) in self.outlets]
            wanted += [(t, self.wait_for_viewers) for t in self._run_topics() + scans]
        out = []
        for t, nodes in wanted:
            readers = {i.node_name for i in self.get_subscriptions_info_by_topic(t)}
            out += [(t, r) for r in nodes if r not in readers]
        return out

    def _check_alone(self):
        """One simulator per domain: the launcher checks before it starts this one, but on a loaded machine its
        discovery window can close before another run's endpoints are known; this node keeps looking while it waits
        for its agents, and stops with a configuration error (exit 2) if another /swarm/state publisher is there."""
        if self.count_publishers("/swarm/state") > 1:
            fail("swarm_sim: another run's simulator publishes /swarm/state on this ROS_DOMAIN_ID; stop it or use "
                 "another domain")

    def _wait_for_agents(self, executor):
        start = time.monotonic()
        end = start + self.barrier.startup_timeout
        missing = {}
        said = start
        while rclpy.ok() and time.monotonic() < end:
            self._check_alone()
            missing = {n: m for n in self.names if (m := self._missing(n))}
            if missing and time.monotonic() - said > 15.0:
                said = time.monotonic()
                first = ", ".join(f"{n} ({why})" for n, why in list(missing.items())[:5])
                self.get_logger().info(f"after {said - start:.0f} s still waiting for {len(missing)} robots: {first}"
                                       + (", ..." if len(missing) > 5 else ""))
            # (a reader of /clock that must see tick 0, the recorder, is named in wait_for_readers)
            state_ok = self.state_pub.get_subscription_count() >= self.state_subscribers and not self._readers_missing()
            if not missing and state_ok:
                executor.spin_until_future_complete(Future(), timeout_sec=max(0.0, self.startup_grace))
                self._check_alone()
                return
            executor.spin_until_future_complete(Future(), timeout_sec=0.05)
        for n, why in missing.items():
            self._fail(n, f"not ready within the {self.barrier.startup_timeout:.0f} s start-up timeout ({why})")
        if self.state_pub.get_subscription_count() < self.state_subscribers:
            self.get_logger().warning(f"starting with {self.state_pub.get_subscription_count()} of "
                                      f"{self.state_subscribers} readers of /swarm/state")

    def run_lockstep(self, executor) -> int:
        """The tick loop (:func:`swarm_sim.loop.run`), lockstep: each tick's readings are published, then the
        simulator waits until every live robot has answered (resending to the silent ones, failing the gone)."""
        self._wait_for_agents(executor)
        if self.count_publishers(RECORDED_TOPIC):
            self.recorder.engage()            # a recorder that reports its progress: never more than its window behind
        self.wall0, self.epoch0 = time.monotonic(), time.time()
        tm = self.timing
        mark = [time.perf_counter()]          # end of the last section timed

        def present(sensed):
            c1 = time.perf_counter()
            tm["physics_sensors"] += c1 - mark[0]          # the step, the faults, the readings
            self.barrier.begin(self.world.tick, time.monotonic())
            self._future = Future()
            state0 = tm["state"]
            self._publish_tick(sensed)
            rab = [r for r in sensed.readings.get("rab", ()) if r is not None]
            self._rab_readings[0] += sum(map(len, rab))
            self._rab_readings[1] += len(rab)
            mark[0] = time.perf_counter()
            tm["publish"] += mark[0] - c1 - (tm["state"] - state0)

        def answer(sensed):
            while not self.barrier.complete() and rclpy.ok():
                executor.spin_until_future_complete(self._future, timeout_sec=self.resend_period)
                if self.barrier.complete():
                    break
                for n, reason in self.barrier.expire(time.monotonic()):
                    self._fail(n, reason)
                for n in self.barrier.waiting():
                    if n in self.barrier.started and self.count_publishers(self._answer_topic(n)) == 0:
                        self._fail(n, f"its agent left the graph (no {self._answer_topic(n)} publisher)")
                waiting = self.barrier.waiting()
                if waiting:
                    self.resends += 1            # a stall: no answer within resend_period (the report counts them)
                    self._publish_tick(sensed, only=set(waiting))
            said = loop.Answers(data=dict(self._data_tick), grips=dict(self._grip_tick))  # (commands: on arrival)
            self._data_tick.clear()
            self._grip_tick.clear()
            self._hold_for_recorder(executor, self.world.tick + 1)
            c3 = time.perf_counter()
            tm["wait"] += c3 - mark[0]
            mark[0] = c3
            return said

        loop.run(self.world, self.faults, self._finished, present, answer, struck=self._struck,
                 stopped=lambda: not rclpy.ok())
        tm["physics_sensors"] += time.perf_counter() - mark[0]
        self._report(executor)
        return 0

    def _flush(self, timeout: float = 2.0):
        """Wait until the readers have acknowledged the last tick's messages: a reliable sample still in flight is
        lost when its writer's process exits, and the bag would miss the end of the run."""
        from rclpy.duration import Duration
        pubs = [self.clock_pub, self.state_pub, self.events_pub, self.tf_pub, self.markers_pub,
                *(o.publisher for o in self.outlets.values()), *(k.publisher for k in self.links.values())]
        end = time.monotonic() + timeout
        late = []
        for pub in pubs:
            left = max(0.0, end - time.monotonic())
            if not pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9))):
                late.append(pub.topic_name)
        if late:
            self.get_logger().warning(f"readers of {', '.join(late[:5])}{', ...' if len(late) > 5 else ''} did not "
                                      f"acknowledge the last tick's messages within {timeout:g} s")

    def _report(self, executor):
        wall = time.monotonic() - getattr(self, "wall0", time.monotonic())
        epoch1 = time.time()
        if getattr(self, "last_state", None) is not None:
            self._hold_for_recorder(executor, self.last_state.tick, window=0)     # the bag holds the last tick
        self._flush()
        rtf = self.world.t / wall if wall > 0 else float("nan")
        self.get_logger().info(f"finished at t = {self.world.t:.1f} s ({self.world.tick} ticks in {wall:.1f} s wall, "
                               f"{rtf:.1f}x real time): CoM error {self.last_state.com_error:.4f} m, "
                               f"viable {self.last_state.viable}")
        if self.report_file:
            import json
            report = {"robots": len(self.names), "ticks": self.world.tick, "sim_time_s": self.world.t,
                      "wall_time_s": wall, "ticks_per_s": self.world.tick / wall if wall > 0 else None,
                      "real_time_factor": rtf, "failed": dict(self.barrier.failed),
                      "sim_cpu_s": {k: round(v, 4) for k, v in self.timing.items()},
                      "rab_readings_per_robot": self._rab_readings[0] / max(1, self._rab_readings[1]),
                      "late_ticks": self.late_ticks, "resends": self.resends,
                      "recorder_holds": self.recorder_wait[0], "recorder_wait_s": round(self.recorder_wait[1], 3),
                      "tick0_epoch": getattr(self, "epoch0", epoch1), "end_epoch": epoch1,
                      "final_com_error_m": self.last_state.com_error, "final_viable": bool(self.last_state.viable)}
            with open(self.report_file, "w") as f:
                json.dump(report, f, indent=2)

    def run_realtime(self, executor) -> int:
        """The tick loop (:func:`swarm_sim.loop.run`) on the wall clock: each robot's latest command holds."""
        period = self.world.config.period / max(self.rate_factor, 1e-6)
        nxt = [time.monotonic()]
        self.wall0, self.epoch0 = nxt[0], time.time()

        def present(sensed):
            if time.monotonic() - nxt[0] > 0.5 * period:
                self.late_ticks += 1          # this tick is out more than half a period after its wall time
            self._publish_tick(sensed)

        def answer(sensed):
            nxt[0] += period
            executor.spin_until_future_complete(Future(), timeout_sec=max(0.0, nxt[0] - time.monotonic()))
            return loop.Answers()             # (commands and broadcasts are set as they arrive)

        loop.run(self.world, self.faults, self._finished, present, answer, struck=self._struck,
                 stopped=lambda: not rclpy.ok())
        self._report(executor)
        return 0


def main(args=None):
    import argparse
    argv = sys.argv if args is None else args
    ap = argparse.ArgumentParser(prog="swarm-sim", description=__doc__.split("\n\n")[0],
                                 epilog=parameter_help(parameters.table()),
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    rclpy.init(args=argv)
    try:
        node = SimNode()
    except (PayloadError, ParameterError, PlacementError, ConfigError) as exc:
        rclpy.try_shutdown()
        fail(f"swarm_sim: {exc}")
    executor = make_executor(node.executor_kind)
    loop = (lambda: node.run_lockstep(executor)) if node.mode == "lockstep" else (lambda: node.run_realtime(executor))
    sys.exit(run_nodes([node], executor, loop))


if __name__ == "__main__":
    main()
