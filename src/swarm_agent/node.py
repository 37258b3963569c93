"""ROS 2 node of one agent: turns its robot's sensor messages into :class:`Controller` inputs and back.

All topics but ``/swarm/status`` are relative to the node's namespace (the robot), so ``--ros-args -r`` remaps them:
it subscribes the sensor units of :mod:`swarm_core.sensors` (``proximity``: LaserScan, ``rab``: RangeAndBearing and,
for methods that need it, ``odom``: nav_msgs/Odometry) and publishes the actuator units of
:mod:`swarm_core.actuators`: ``actuation`` (swarm_msgs/Actuation: the wheel command and the bytes to broadcast in one
message, stamped with the tick it answers), and ``/swarm/status`` (AgentStatus).

An agent keeps time from its inputs, not from ``/clock``: every sensor message is stamped with the tick it belongs
to, and the agent counts time in those ticks (its heartbeat too), so it runs without ``use_sim_time`` and nobody but
the tools reads ``/clock``. In lockstep that is exact; in realtime mode the stamps are the simulator's sim time all
the same.

Run one robot per process (``swarm-agent --ros-args -r __ns:=/fb0``) or several in one process
(``swarm-agent --robots fb0,fb1,fb2``), which is the way past about 50 robots.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
import traceback

import rclpy
from rclpy.node import Node
from swarm_msgs.msg import AgentStatus

from swarm_core import actuators, cdr, footbot, sensors
from swarm_core.units import stamp_to_s
from swarm_ros_util import (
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
)

from . import methods, parameters
from .controller import Params, Sensors

REPLAN_TIMEOUT = 60.0       # [s, wall clock] longest wait for a re-plan's answer before keeping the old slot
REPLAN_HOLD = 3.0           # [s, wall clock] longest a tick waits for it (the simulator's agent_timeout is 5 s)


class AgentNode(Node):
    def __init__(self, robot: str | None = None, hub=None, **kw):
        """``hub``: the process's :class:`BundleHub` when its robots' traffic travels in bundles (lockstep), else
        None (this node's own topics)."""
        super().__init__("agent", namespace=f"/{robot}" if robot else None, **kw)
        self.hub = hub
        self.robot = robot or self.get_namespace().strip("/") or "fb0"
        table = parameters.table()
        name = table["method"][0]
        overrides = self._parameter_overrides
        if "method" in overrides:
            name = overrides["method"].value
        if name not in methods.METHODS:
            raise ParameterError(f"parameter 'method': unknown method {name!r}; choose one of "
                                 f"{', '.join(methods.NAMES)}")
        method = methods.METHODS[name]
        # the method sets the controller's defaults; each parameter given explicitly overrides them
        chosen = {"dispersion": overrides["dispersion"].value} if "dispersion" in overrides else {}
        try:
            table.update(parameters.controller_defaults(method.params_with(chosen)))
        except ValueError as exc:
            raise ParameterError(f"parameter 'dispersion': {exc}") from None
        values = declare_table(self, table)
        self.status_period = values.pop("status_period")
        tick_rate = values.pop("tick_rate")
        raw = values.pop("raw_io")
        values.pop("method")
        plan = values.pop("plan")
        goal = values.pop("goal")
        values["goal"] = tuple(goal[:2]) if len(goal) >= 2 and not any(math.isnan(g) for g in goal[:2]) else ()
        outline = values.pop("lane_outline")
        values["lane_outline"] = () if any(math.isnan(v) for v in outline) else tuple(float(v) for v in outline)
        if values["lane_outline"] and (len(outline) < 6 or len(outline) % 2):
            raise ParameterError(f"parameter 'lane_outline': {len(outline)} numbers, not x, y pairs of at least "
                                 "3 vertices")
        if method.needs_plan and not values["goal"]:
            raise ParameterError(f"method {method.name} needs parameter 'goal' (the robot's planned slot [x, y])")
        try:
            self.controller = method.controller(self.robot, Params.from_dict(values))
        except ValueError as exc:
            raise ParameterError(str(exc)) from None
        self._plan = self._plan_client = None
        self._asked = None           # the roster of the re-plan asked for
        self._plan_answer = None     # its (goal or None, why), once answered
        self._deferred = None        # (tick, inputs) of a tick waiting for that answer
        self._asked_at = 0.0
        self._deferred_since = 0.0
        self._late = False           # the re-plan's answer came after REPLAN_HOLD: take it when it comes
        if plan and self.controller.p.replan:
            try:
                self._plan = json.loads(plan)
                self.controller.plan_roster = frozenset(self._plan["goals"])
            except (ValueError, KeyError, TypeError) as exc:
                raise ParameterError(f"parameter 'plan': not a launch plan ({exc})") from None
            from swarm_msgs.srv import PlanGrasp

            from oddrugs_planner import client, slots  # (scipy) loaded now: a re-plan must not wait for it
            self._slots, self._request_message = slots, client.request_message
            self._plan_client = self.create_client(PlanGrasp, "/plan_grasp")
        if tick_rate <= 0:
            raise ParameterError(f"parameter 'tick_rate' must be positive, got {tick_rate}")
        self.period = 1.0 / tick_rate    # [s] one tick
        self._pending: dict[int, dict] = {}
        self._answered = -1
        self._answer = None
        self._last_status = -math.inf
        self._last_state = None
        self._failed = False

        self.outlet = Outlet(self, actuators.actuation, actuators.actuation.NAME, raw)
        self.status_pub = self.create_publisher(AgentStatus, "/swarm/status", RELIABLE)
        use_pose = method.needs_odometry or bool(values["goal"])
        self.inputs = [u for u in sensors.UNITS if not sensors.optional(u) or use_pose]
        for u in self.inputs if hub is None else ():     # (bundled: the hub hands this node its robot's packets)
            subscribe(self, u, u.NAME, lambda stamp, value, f=u.FIELD: self._on(f, stamp, value), raw)
        self.need = {u.FIELD for u in self.inputs}
        self._params_pub = publish_parameters(self)

    # ---- one tick ---------------------------------------------------------------------------------------------
    def _on(self, field: str, stamp, value):
        k = tick_of(stamp_to_s(*stamp), self.period)
        if k <= self._answered:
            if k == self._answered and self._answer is not None:
                self._publish_answer(*self._answer)   # the simulator resent this tick: our answer was lost
            return
        got = self._pending.setdefault(k, {"stamp": stamp})
        got[field] = value
        if self.need <= got.keys():
            for old in [t for t in self._pending if t <= k]:
                del self._pending[old]
            self._step(k, got)

    def _step(self, k, got):
        t = stamp_to_s(*got["stamp"])
        if not self._failed and self._replan_due(k, got, t):
            return                    # this tick waits for the planner (in lockstep the simulator waits with it)
        stamp = got.pop("stamp")
        sensors_now = Sensors(t, **got)
        left = right = 0.0
        if not self._failed:
            try:
                left, right = self.controller.step(sensors_now)
            except Exception:  # noqa: BLE001 - a controller bug stops this robot, not the run
                self._failed = True
                self.controller.fail()
                self.get_logger().error(f"controller of {self.robot} failed at t = {t:.1f} s; robot stopped:\n"
                                        f"{traceback.format_exc(limit=4)}")
        twist = footbot.wheels_to_twist(left, right)
        data = self.controller.broadcast()
        grip = self.controller.grip and not self._failed
        self._answered, self._answer = k, (stamp, twist, data, grip)
        self._publish_answer(stamp, twist, data, grip)
        if self.controller.replan_request is not None and self._asked != self.controller.replan_request:
            self._ask_plan(t)
        st = self.controller.state
        if st != self._last_state or t - self._last_status >= self.status_period - 1e-9:
            self._publish_status(stamp, t)

    # ---- re-planning (planned methods, ``replan``) ---------------------------------------------------------------
    def _replan_due(self, k, got, t) -> bool:
        """Before the step of tick ``k``: give the controller its re-plan if it takes effect now. True if the tick
        must wait for the planner's answer (then it runs when the answer comes). The wait is at most REPLAN_HOLD
        wall seconds, below the simulator's agent_timeout: a planner slower than that (a loaded machine) makes this
        robot go on with its old slot and take the new one at the first tick after the answer (logged: such a run
        is no longer reproducible tick for tick)."""
        c = self.controller
        if c.replan_request is None or t < c.replan_at - 1e-9:
            return False
        if self._plan_answer is None and time.monotonic() - self._asked_at > REPLAN_TIMEOUT:
            self._plan_answer = (None, f"no answer in {REPLAN_TIMEOUT:.0f} s")
        if self._plan_answer is None:
            if self._late:
                return False
            now = time.monotonic()
            if self._deferred is None or self._deferred[0] != k:
                self._deferred_since = now
            if now - self._deferred_since <= REPLAN_HOLD:
                self._deferred = (k, got)     # (a resent tick checks the time again)
                return True
            self._deferred, self._late = None, True
            self.get_logger().warning(f"{self.robot}: the re-plan due at t = {c.replan_at:.1f} s is {REPLAN_HOLD:g} s "
                                      "late; going on with the old slot until it comes (this run will not repeat "
                                      "tick for tick)")
            return False
        goal, why = self._plan_answer
        roster = c.replan_request
        if goal is None:
            self.get_logger().error(f"{self.robot}: re-plan at t = {t:.1f} s for {len(roster)} robots: {why}; "
                                    "keeping the old slot")
        else:
            self.get_logger().info(f"{self.robot}: re-planned for {len(roster)} robots, from t = {t:.1f} s: slot "
                                   f"({goal[0]:.3f}, {goal[1]:.3f})")
        c.set_plan(roster, goal, t)
        self._asked, self._plan_answer, self._late = None, None, False
        return False

    def _ask_plan(self, t) -> None:
        """The robots heard changed: ask ``/plan_grasp`` for the ones heard now (answered in the background)."""
        roster = self.controller.replan_request
        self._asked, self._plan_answer = roster, None
        if self._plan_client is None or not self._plan_client.service_is_ready():
            self._plan_answer = (None, "/plan_grasp is not available")
            return
        self._asked_at = time.monotonic()
        future = self._plan_client.call_async(self._request_message(self._slots.replan_fields(self._plan, roster)))
        future.add_done_callback(lambda f, r=roster: self._on_plan(f, r))

    def _on_plan(self, future, roster):
        res = future.result()
        if res is None or not res.success:
            self._answered_plan(roster, None, f"planning failed: {res.message if res else 'no answer'}")
        else:
            goal = self._slots.reassign(self._plan, roster, [(p.x, p.y) for p in res.positions]).get(self.robot)
            self._answered_plan(roster, goal, "" if goal else "no slot for this robot")

    def _answered_plan(self, roster, goal, why: str):
        if roster != self._asked or self._plan_answer is not None:
            return
        self._plan_answer = (goal, why)
        if self._deferred is not None:
            k, got = self._deferred
            self._deferred = None
            self._step(k, got)

    def _publish_answer(self, stamp, twist, data, grip=False):
        """The actuation of the tick of ``stamp`` (sec, nanosec): wheels, broadcast and gripper in one message."""
        if self.hub is None:
            self.outlet.publish(stamp, self.robot, (twist[0], twist[1], data, grip))
            return
        raw = actuators.actuation.encode(stamp, self.robot, (twist[0], twist[1], data, grip))
        self.hub.answer(stamp, (self.outlet.topic, actuators.actuation.MSG_TYPE, raw))
        if self.outlet.get_subscription_count():        # someone reads this robot's own topic: it gets it too
            self.outlet.publisher.publish(raw)

    def _publish_status(self, stamp, t):
        """The heartbeat of the tick of ``stamp`` (AgentStatus, serialized by :mod:`swarm_core.cdr`)."""
        c = self.controller
        self.status_pub.publish(cdr.encode_agent_status(
            stamp, f"{self.robot}/base_link", self.robot, int(c.state), c.state.name, bool(c.ready), int(c.cycle),
            bool(c.contact), float(c.com_error_estimate)))
        self._last_status, self._last_state = t, c.state


class BundleHub:
    """An agent process's end of its bundle pair (swarm_core.bundles): each tick's readings bundle is split into
    its robots' packets, each handed to that robot's node only (as its own subscriptions would), and the answers
    the nodes give while it is handled go back as one bundle. An answer given later (a tick that waited for a
    re-plan) goes at once, in a bundle of its own."""

    def __init__(self, group: str, readers: int = 1):
        self.group = group
        self.readers = readers      # the answers' readers to be matched before the first answer: simulator, recorder
        self.nodes: dict = {}
        self._batch = None          # the answers of the bundle being handled, by topic (a resent tick that a robot
        #                             hears on two sensors is answered once)
        self.link = None

    def attach(self, node: Node, agents: list) -> None:
        from swarm_core import bundles
        from swarm_ros_util.bundle import BundleLink
        self.nodes = {a.robot: a for a in agents}
        self.link = BundleLink(node, self.group, bundles.answers_topic(self.group),
                               bundles.readings_topic(self.group), self._deliver, self._flush)
        self._batch = {}
        self._poll = node.create_timer(0.01, self._check_matched)

    def _check_matched(self) -> None:
        """Start-up handshake: once the simulator's and the recorder's readers have matched the answers' publisher,
        say hello (an empty bundle); the simulator starts tick 0 only after every bundled process has. The graph lists
        a reader before this process's publisher has matched it (1.5 s later, measured, on an idle machine), and an
        answer sent before then is lost to that reader: the tick is resent and the bag differs from the run's."""
        if self.link.publisher.get_subscription_count() >= self.readers:
            self._matched = True
            self.link.hello()
            self._poll.cancel()

    def _deliver(self, topic, type_name, data):
        from swarm_core.cdr import CdrError
        from swarm_ros_util.bundle import split_topic
        self._handling = True
        robot, unit_name = split_topic(topic)
        node, unit = self.nodes.get(robot), sensors.BY_NAME.get(unit_name)
        if node is None or unit is None or unit not in node.inputs:
            return
        try:
            stamp, value = unit.decode(data)
        except CdrError as exc:
            node.get_logger().warning(f"{topic} in a bundle: dropped a malformed message ({exc})",
                                      throttle_duration_sec=5.0)
            return
        node._on(unit.FIELD, stamp, value)

    def answer(self, stamp, packet) -> None:
        if self._batch is None:
            return
        if not self._matched:
            return              # (before the handshake: the simulator resends the tick)
        self._batch[packet[0]] = (stamp, packet)
        if not self._handling:
            self._flush()

    _handling = False
    _matched = False

    def _flush(self):
        self._handling = False
        batch, self._batch = self._batch, {}
        if batch:
            self.link.send(next(iter(batch.values()))[0], [p for _, p in batch.values()])


def main(args=None):
    argv = sys.argv if args is None else args
    ros_args = rclpy.utilities.remove_ros_args(argv)
    ap = argparse.ArgumentParser(prog="swarm-agent", description=__doc__.split("\n")[0],
                                 epilog=parameter_help(parameters.table()),
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--robots", default="", help="comma-separated robot names to run in this process "
                                                 "(default: one robot, named by the node namespace)")
    ap.add_argument("--executor", default="events", choices=("single", "events"),
                    help="rclpy executor: events (EventsExecutor, faster) or single (SingleThreadedExecutor)")
    ap.add_argument("--bundle-readers", type=int, default=1, metavar="N",
                    help="--bundle: readers of the answers (the simulator, and the recorder when one records) to "
                         "be matched before the first answer")
    ap.add_argument("--bundle", default="", metavar="GROUP",
                    help="lockstep: these robots' readings and answers travel in one bundle per tick each way "
                         "(/swarm/bundle/GROUP/readings and /answers: the simulator's 'bundles' parameter names the "
                         "same robots); needs --robots")
    opts = ap.parse_args(ros_args[1:])
    names = [n for n in opts.robots.split(",") if n] or [None]
    if opts.bundle and (names == [None] or "/" in opts.bundle):
        fail("swarm_agent: --bundle needs --robots (the robots of the bundle) and a group name without '/'")
    rclpy.init(args=argv)
    hub = BundleHub(opts.bundle, opts.bundle_readers) if opts.bundle else None
    try:
        nodes = [AgentNode(n, hub) for n in names]
        if hub is not None:
            link = Node(f"bundle_{opts.bundle}", use_global_arguments=False)    # (keeps no time: off /clock)
            hub.attach(link, nodes)
            nodes.append(link)
    except ParameterError as exc:
        rclpy.try_shutdown()
        fail(f"swarm_agent: {exc}")
    sys.exit(run_nodes(nodes, make_executor(opts.executor)))


if __name__ == "__main__":
    main()
