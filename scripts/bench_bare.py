#!/usr/bin/env python3
"""The messaging floor of the lockstep graph: the simulator's and agents' exact topics, QoS and executor, with no
physics, sensors or controller (for scripts/bench_sim.py, which runs it beside the real nodes on the same machine).

Per robot and tick the "simulator" publishes ``proximity`` (LaserScan, 24 rays) and ``rab`` (RangeAndBearing, one
reading per other robot plus the beacon), and ``/clock`` once; each "agent" (use_sim_time) answers ``rab_data`` and
``cmd_vel`` stamped with the tick once it has both sensor messages; the simulator waits for every answer before the
next tick. Messages are built once and only re-stamped, so the figure is DDS plus rclpy's conversions.

Variants, to price each message of the design: ``--no-data`` (agents answer ``cmd_vel`` only, the simulator waits
for it only), ``--no-clock`` (agents without use_sim_time, so nobody but the recorder would read ``/clock``).

Usage: bench_bare.py sim N TICKS REPORT.json [--no-data] | bench_bare.py agent NAME[,NAME...] [--no-data] [--no-clock]
"""
from __future__ import annotations

import json
import sys
import time

import rclpy
from geometry_msgs.msg import TwistStamped
from rclpy.node import Node
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from swarm_msgs.msg import RabData, RabReading, RangeAndBearing

from swarm_ros_util import RELIABLE, from_time_msg, make_executor, run_nodes, to_time_msg

TICK = 0.1


NO_DATA = "--no-data" in sys.argv


class BareSim(Node):
    def __init__(self, n: int):
        super().__init__("bare_sim")
        self.kinds = 1 if NO_DATA else 2
        self.names = [f"fb{i}" for i in range(n)]
        self.clock = self.create_publisher(Clock, "/clock", RELIABLE)
        self.pubs = {}
        self.got = set()
        self.k = 0
        self.future = Future()
        for name in self.names:
            scan = LaserScan()
            scan.header.frame_id = f"{name}/base_link"
            scan.ranges = [float("inf")] * 24
            scan.intensities = [0.0] * 24
            rab = RangeAndBearing()
            rab.header.frame_id = scan.header.frame_id
            rab.readings = [RabReading(sender=o, range=1.0, bearing=0.5, data=b"S\x01\x00\x03")
                            for o in self.names if o != name] + [RabReading(sender="payload", range=1.0)]
            self.pubs[name] = (self.create_publisher(LaserScan, f"/{name}/proximity", RELIABLE), scan,
                               self.create_publisher(RangeAndBearing, f"/{name}/rab", RELIABLE), rab)
            self.create_subscription(TwistStamped, f"/{name}/cmd_vel", lambda m, n=name: self.on(n, "c", m), RELIABLE)
            self.create_subscription(RabData, f"/{name}/rab_data", lambda m, n=name: self.on(n, "d", m), RELIABLE)

    def on(self, name, kind, msg):
        if round(from_time_msg(msg.header.stamp) / TICK) == self.k:
            self.got.add((name, kind))
            if len(self.got) == self.kinds * len(self.names) and not self.future.done():
                self.future.set_result(True)

    def publish(self):
        stamp = to_time_msg(self.k * TICK)
        self.clock.publish(Clock(clock=stamp))
        for sp, scan, rp, rab in self.pubs.values():
            scan.header.stamp = rab.header.stamp = stamp
            sp.publish(scan)
            rp.publish(rab)

    def matched(self) -> bool:
        return all(self.count_publishers(f"/{n}/cmd_vel") and (NO_DATA or self.count_publishers(f"/{n}/rab_data"))
                   and self.pubs[n][0].get_subscription_count() and self.pubs[n][2].get_subscription_count()
                   for n in self.names)


class BareAgent(Node):
    def __init__(self, name: str):
        super().__init__("agent", namespace=f"/{name}")
        self.cmd = self.create_publisher(TwistStamped, f"/{name}/cmd_vel", RELIABLE)
        self.data = self.create_publisher(RabData, f"/{name}/rab_data", RELIABLE)
        self.c, self.d = TwistStamped(), RabData()
        self.c.header.frame_id = f"{name}/base_link"
        self.d.data = b"S\x01\x00\x03"
        self.pending = {}
        self.create_subscription(LaserScan, f"/{name}/proximity", lambda m: self.on("p", m), RELIABLE)
        self.create_subscription(RangeAndBearing, f"/{name}/rab", lambda m: self.on("r", m), RELIABLE)

    def on(self, kind, msg):
        k = round(from_time_msg(msg.header.stamp) / TICK)
        got = self.pending.setdefault(k, set())
        got.add(kind)
        if len(got) == 2:
            del self.pending[k]
            self.c.header.stamp = self.d.header.stamp = msg.header.stamp
            if not NO_DATA:
                self.data.publish(self.d)
            self.cmd.publish(self.c)


def main():
    role = sys.argv[1]
    if role == "agent":
        rclpy.init(args=["--ros-args", "-p", f"use_sim_time:={'false' if '--no-clock' in sys.argv else 'true'}"])
        nodes = [BareAgent(n) for n in sys.argv[2].split(",")]
        sys.exit(run_nodes(nodes, make_executor("events")))
    n, ticks, report = int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    rclpy.init()
    sim = BareSim(n)
    ex = make_executor("events")
    ex.add_node(sim)
    end = time.monotonic() + 120
    while not sim.matched() and time.monotonic() < end:
        ex.spin_until_future_complete(Future(), timeout_sec=0.05)
    ex.spin_until_future_complete(Future(), timeout_sec=1.0)    # the same start-up grace as the simulator
    if not sim.matched():
        sys.exit("bench_bare: not every agent was discovered within 120 s")
    t0 = time.monotonic()
    while sim.k < ticks:
        sim.got, sim.future = set(), Future()
        sim.publish()
        while not sim.future.done():
            ex.spin_until_future_complete(sim.future, timeout_sec=0.5)
            if not sim.future.done():
                sim.publish()          # a lost first message: resend, as the simulator does
        sim.k += 1
    wall = time.monotonic() - t0
    with open(report, "w") as f:
        json.dump({"robots": n, "ticks": ticks, "wall_time_s": wall, "ticks_per_s": ticks / wall}, f)
    sim.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
