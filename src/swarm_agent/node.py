"""ROS 2 node of one agent: turns its robot's sensor messages into :class:`Controller` inputs and back.

Subscribes ``/<robot>/proximity`` (LaserScan), ``/<robot>/rab`` (RangeAndBearing) and, for planned methods,
``/<robot>/odom`` (nav_msgs/Odometry, the positioning sensor). Publishes ``/<robot>/cmd_vel`` (TwistStamped,
stamped with the tick it answers), ``/<robot>/rab_data`` (RabData) and ``/swarm/status`` (AgentStatus).

Run one robot per process (``swarm-agent --ros-args -r __ns:=/fb0``) or several in one process
(``swarm-agent --robots fb0,fb1,fb2``), which is the way past about 50 robots.
"""
from __future__ import annotations

import argparse
import math
import sys
import traceback
from dataclasses import fields

import rclpy
from geometry_msgs.msg import TwistStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from sensor_msgs.msg import LaserScan
from swarm_msgs.msg import AgentStatus, RabData, RangeAndBearing

from swarm_core import footbot
from swarm_core.units import stamp_to_s
from swarm_ros_util import (RELIABLE, ParameterError, cdr, declare, decode_raw, fail, from_time_msg, make_executor,
                            run_nodes, tick_of)

from .controller import FAILED, STATE_NAMES, Controller, Params, Reading, Sensors


def _yaw(q) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class AgentNode(Node):
    def __init__(self, robot: str | None = None, **kw):
        super().__init__("agent", namespace=f"/{robot}" if robot else None, **kw)
        self.robot = robot or self.get_namespace().strip("/") or "fb0"
        defaults = Params()
        values = {}
        for f in fields(Params):
            default = [float("nan"), float("nan")] if f.name == "goal" else getattr(defaults, f.name)
            values[f.name] = declare(self, f.name, default)
        self.status_period = declare(self, "status_period", 1.0, "sim seconds between heartbeats on /swarm/status")
        tick_rate = declare(self, "tick_rate", 10.0, "must match the simulator's")
        self.raw_io = declare(self, "raw_io", True, "proximity, rab, cmd_vel and rab_data as serialized CDR "
                                                    "(swarm_ros_util.cdr), skipping rclpy's message conversion")
        goal = values.pop("goal")
        values["goal"] = tuple(goal[:2]) if len(goal) >= 2 and not any(math.isnan(g) for g in goal[:2]) else ()
        self.controller = Controller(self.robot, Params.from_dict(values))
        if tick_rate <= 0:
            raise ParameterError(f"parameter 'tick_rate' must be positive, got {tick_rate}")
        self.tick = 1.0 / tick_rate
        self.use_pose = bool(values["goal"])
        self._pending: dict[int, dict] = {}
        self._answered = -1
        self._answer = None
        self._last_status = -math.inf
        self._last_state = None
        self._failed = False

        ns = f"/{self.robot}"
        self.cmd_pub = self.create_publisher(TwistStamped, f"{ns}/cmd_vel", RELIABLE)
        self.data_pub = self.create_publisher(RabData, f"{ns}/rab_data", RELIABLE)
        self.status_pub = self.create_publisher(AgentStatus, "/swarm/status", RELIABLE)
        self.create_subscription(LaserScan, f"{ns}/proximity", lambda m: self._on("prox", m), RELIABLE,
                                 raw=self.raw_io)
        self.create_subscription(RangeAndBearing, f"{ns}/rab", lambda m: self._on("rab", m), RELIABLE,
                                 raw=self.raw_io)
        if self.use_pose:
            self.create_subscription(Odometry, f"{ns}/odom", lambda m: self._on("odom", m), RELIABLE)
        self.need = {"prox", "rab"} | ({"odom"} if self.use_pose else set())

    # ---- one tick ---------------------------------------------------------------------------------------------
    _DECODE = {"prox": cdr.decode_laser_scan, "rab": cdr.decode_range_and_bearing}
    _TOPIC = {"prox": "proximity", "rab": "rab"}

    def _on(self, kind, msg):
        if self.raw_io and kind in self._DECODE:
            got = decode_raw(self, f"/{self.robot}/{self._TOPIC[kind]}", self._DECODE[kind], msg)
            if got is None:
                return
            # prox: (stamp, intensities); rab: (stamp, [(sender, range, bearing, data), ...])
            stamp, fields = got
            msg = (stamp, fields[-1])
            t = stamp_to_s(*stamp)
        else:
            t = from_time_msg(msg.header.stamp)
        k = tick_of(t, self.tick)
        if k <= self._answered:
            if k == self._answered and self._answer is not None:
                self._publish_answer(*self._answer)   # the simulator resent this tick: our answer was lost
            return
        got = self._pending.setdefault(k, {})
        got[kind] = msg
        if self.need <= got.keys():
            for old in [t for t in self._pending if t <= k]:
                del self._pending[old]
            self._step(k, got)

    def _step(self, k, got):
        pose = None
        if "odom" in got:
            o = got["odom"].pose.pose
            pose = (o.position.x, o.position.y, _yaw(o.orientation))
        if self.raw_io:
            stamp, intensities = got["prox"]
            t = stamp_to_s(*stamp)
            sensors = Sensors(t, intensities.tolist(), [Reading(*r) for r in got["rab"][1]], pose)
        else:
            stamp = got["prox"].header.stamp
            stamp = (stamp.sec, stamp.nanosec)
            t = stamp_to_s(*stamp)
            sensors = Sensors(t, list(got["prox"].intensities),
                              [Reading(r.sender, r.range, r.bearing, bytes(r.data)) for r in got["rab"].readings],
                              pose)
        left = right = 0.0
        if not self._failed:
            try:
                left, right = self.controller.step(sensors)
            except Exception:  # noqa: BLE001 - a controller bug stops this robot, not the run
                self._failed = True
                self.controller.state = FAILED
                self.get_logger().error(f"controller of {self.robot} failed at t = {t:.1f} s; robot stopped:\n"
                                        f"{traceback.format_exc(limit=4)}")
        v, w = footbot.wheels_to_twist(left, right)
        data = self.controller.broadcast()
        self._answered, self._answer = k, (stamp, v, w, data)
        self._publish_answer(stamp, v, w, data)
        st = self.controller.state
        if st != self._last_state or t - self._last_status >= self.status_period - 1e-9:
            self._publish_status(stamp, t)

    def _publish_answer(self, stamp, v, w, data):
        """rab_data then cmd_vel for the tick of ``stamp`` (sec, nanosec)."""
        frame = f"{self.robot}/base_link"
        if self.raw_io:
            self.data_pub.publish(cdr.encode_rab_data(stamp, "", data))
            self.cmd_pub.publish(cdr.encode_twist_stamped(stamp, frame, (float(v), 0.0, 0.0), (0.0, 0.0, float(w))))
            return
        d = RabData()
        d.header.stamp.sec, d.header.stamp.nanosec = stamp
        d.data = data
        self.data_pub.publish(d)
        c = TwistStamped()
        c.header.stamp.sec, c.header.stamp.nanosec = stamp
        c.header.frame_id = frame
        c.twist.linear.x = float(v)
        c.twist.angular.z = float(w)
        self.cmd_pub.publish(c)

    def _publish_status(self, stamp, t):
        c = self.controller
        m = AgentStatus()
        m.header.stamp.sec, m.header.stamp.nanosec = stamp
        m.header.frame_id = f"{self.robot}/base_link"
        m.robot = self.robot
        m.state = c.state
        m.state_name = STATE_NAMES[c.state]
        m.ready = c.ready
        m.cycle = c.cycle
        m.contact = c.contact
        m.com_error_estimate = float(c.com_error_estimate)
        self.status_pub.publish(m)
        self._last_status, self._last_state = t, c.state


def main(args=None):
    argv = sys.argv if args is None else args
    ros_args = rclpy.utilities.remove_ros_args(argv)
    ap = argparse.ArgumentParser(prog="swarm-agent", description=__doc__.split("\n")[0])
    ap.add_argument("--robots", default="", help="comma-separated robot names to run in this process "
                                                 "(default: one robot, named by the node namespace)")
    ap.add_argument("--executor", default="events", choices=("single", "events"),
                    help="rclpy executor: events (EventsExecutor, faster) or single (SingleThreadedExecutor)")
    opts = ap.parse_args(ros_args[1:])
    rclpy.init(args=argv)
    names = [n for n in opts.robots.split(",") if n] or [None]
    try:
        nodes = [AgentNode(n) for n in names]
    except ValueError as exc:
        rclpy.try_shutdown()
        fail(f"swarm_agent: {exc}")
    sys.exit(run_nodes(nodes, make_executor(opts.executor)))


if __name__ == "__main__":
    main()
