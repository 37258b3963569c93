#!/usr/bin/env python3
"""The messaging floor of the lockstep graph: the simulator's and agents' exact topics, types, QoS, executor and
process layout, with no physics, sensors or controller (for scripts/bench_sim.py, which runs it beside the real nodes
on the same machine, like for like).

Per robot and tick the "simulator" publishes ``proximity`` (LaserScan, 24 rays) and ``rab`` (RangeAndBearing with
READINGS readings: the real run's mean), plus ``/clock`` and ``/swarm/state`` once; each "agent" node (no
use_sim_time: agents keep time from their input stamps) answers one ``actuation`` (swarm_msgs/Actuation) stamped with
the tick once it has both sensor messages; the simulator waits for every answer before the next tick. Every message is
serialized once and only re-stamped (the real nodes publish serialized CDR too, ``raw_io``), so the figure is DDS and
rclpy's callbacks: the speed no simulator with this design can exceed here.

With ``--bundles``, the lockstep bundle transport of the launcher's default (swarm_core.bundles): one
swarm_msgs/Bundle per agent process and tick each way, its packets the same per-robot messages' bytes.

Usage: bench_bare.py sim N TICKS READINGS REPORT.json [GROUP=NAME,NAME... ...]
       bench_bare.py agent NAME[,NAME...] [GROUP]
"""
from __future__ import annotations

import json
import struct
import sys
import time

import rclpy
from rclpy.node import Node
from rclpy.serialization import serialize_message
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from swarm_msgs.msg import Actuation, Bundle, RabReading, RangeAndBearing, SwarmState

from swarm_core import bundles
from swarm_core import run as run_contract
from swarm_core.units import s_to_stamp
from swarm_ros_util import RELIABLE, make_executor, run_nodes

TICK = 0.1
_STAMP = struct.Struct("<iI")     # header.stamp right after the 4-byte CDR encapsulation


def restamp(data: bytes, stamp) -> bytes:
    return data[:4] + _STAMP.pack(*stamp) + data[12:]


def tick_of(data: bytes) -> int:
    sec, nsec = _STAMP.unpack_from(data, 4)
    return round((sec + nsec * 1e-9) / TICK)


class BareSim(Node):
    def __init__(self, n: int, readings: int, groups: dict | None = None):
        super().__init__("bare_sim")
        self.groups = groups or {}
        self.links = {g: (self.create_publisher(Bundle, bundles.readings_topic(g), RELIABLE),
                          self.create_subscription(Bundle, bundles.answers_topic(g), self.on_bundle, RELIABLE,
                                                   raw=True)) for g in self.groups}
        self.names = run_contract.robot_names(n)
        self.clock = self.create_publisher(Clock, "/clock", RELIABLE)
        self.state = self.create_publisher(SwarmState, "/swarm/state", RELIABLE)
        s = SwarmState()
        s.robots = self.names
        s.contact = s.failed = [False] * n
        s.status, s.load_shares = [0] * n, [0.0] * n
        self.state_bytes = serialize_message(s)
        self.clock_bytes = serialize_message(Clock())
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
            others = [o for o in self.names if o != name] * (readings // max(1, n - 1) + 1)
            rab.readings = [RabReading(sender=o, range=1.0, bearing=0.5, data=b"S\x01\x00\x03")
                            for o in others[:max(0, readings - 1)]] + [RabReading(sender="payload", range=1.0)]
            self.pubs[name] = (self.create_publisher(LaserScan, f"/{name}/proximity", RELIABLE),
                               serialize_message(scan),
                               self.create_publisher(RangeAndBearing, f"/{name}/rab", RELIABLE),
                               serialize_message(rab))
            if not self.groups:
                self.create_subscription(Actuation, f"/{name}/actuation", lambda m, n=name: self.on(n, m),
                                         RELIABLE, raw=True)

    def on_bundle(self, raw):
        for topic, _, data in bundles.decode_bundle(raw)[2]:
            self.on(topic.split("/")[1], data)

    def on(self, name, data):
        if tick_of(data) == self.k:
            self.got.add(name)
            if len(self.got) == len(self.names) and not self.future.done():
                self.future.set_result(True)

    def publish(self, only=None):
        stamp = s_to_stamp(self.k * TICK)
        if only is None:
            self.clock.publish(restamp(self.clock_bytes, stamp))
        for g, members in self.groups.items():
            if only is None or set(members) & only:
                packets = [(f"/{name}/{unit}", t, restamp(msg, stamp)) for name in members
                           for unit, t, msg in (("proximity", "sensor_msgs/msg/LaserScan", self.pubs[name][1]),
                                                ("rab", "swarm_msgs/msg/RangeAndBearing", self.pubs[name][3]))]
                self.links[g][0].publish(bundles.encode_bundle(stamp, g, *zip(*packets)))
        for name, (sp, scan, rp, rab) in self.pubs.items() if not self.groups else ():
            if only is None or name in only:
                sp.publish(restamp(scan, stamp))
                rp.publish(restamp(rab, stamp))
        if only is None:
            self.state.publish(restamp(self.state_bytes, stamp))

    def matched(self) -> bool:
        if self.groups:
            return all(pub.get_subscription_count() and sub.get_publisher_count() for pub, sub in self.links.values())
        return all(self.count_publishers(f"/{n}/actuation") and self.pubs[n][0].get_subscription_count()
                   and self.pubs[n][2].get_subscription_count() for n in self.names)


class BareAgent(Node):
    def __init__(self, name: str):
        super().__init__("agent", namespace=f"/{name}")
        self.out = self.create_publisher(Actuation, "actuation", RELIABLE)
        a = Actuation()
        a.header.frame_id = f"{name}/base_link"
        a.rab_data = b"S\x01\x00\x03"
        self.answer = serialize_message(a)
        self.pending = {}
        self.create_subscription(LaserScan, "proximity", lambda m: self.on("p", m), RELIABLE, raw=True)
        self.create_subscription(RangeAndBearing, "rab", lambda m: self.on("r", m), RELIABLE, raw=True)

    def on(self, kind, data):
        k = tick_of(data)
        got = self.pending.setdefault(k, set())
        got.add(kind)
        if len(got) == 2:
            del self.pending[k]
            self.out.publish(restamp(self.answer, _STAMP.unpack_from(data, 4)))


class BareBundleAgent(Node):
    """The agent processes of a bundle group: each tick's readings bundle answered by one bundle of every robot's
    actuation (the per-robot nodes' work is left out: this is the transport's floor)."""

    def __init__(self, group: str, names: list):
        super().__init__(f"bundle_{group}")
        self.group = group
        self.out = self.create_publisher(Bundle, bundles.answers_topic(group), RELIABLE)
        self.answers = {}
        for name in names:
            a = Actuation()
            a.header.frame_id = f"{name}/base_link"
            a.rab_data = b"S\x01\x00\x03"
            self.answers[f"/{name}/actuation"] = serialize_message(a)
        self.create_subscription(Bundle, bundles.readings_topic(group), self.on, RELIABLE, raw=True)

    def on(self, raw):
        stamp = bundles.decode_bundle(raw)[0]
        topics = list(self.answers)
        self.out.publish(bundles.encode_bundle(stamp, self.group, topics, ["swarm_msgs/msg/Actuation"] * len(topics),
                                               [restamp(self.answers[t], stamp) for t in topics]))


def main():
    role = sys.argv[1]
    if role == "agent":
        rclpy.init(args=["--ros-args", "-p", "use_sim_time:=false"])
        names = sys.argv[2].split(",")
        nodes = [BareBundleAgent(sys.argv[3], names)] if len(sys.argv) > 3 else [BareAgent(n) for n in names]
        sys.exit(run_nodes(nodes, make_executor("events")))
    n, ticks, readings, report = int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
    rclpy.init()
    sim = BareSim(n, readings, {g: m.split(",") for g, _, m in (a.partition("=") for a in sys.argv[6:])})
    ex = make_executor("events")
    ex.add_node(sim)
    end = time.monotonic() + 300
    while not sim.matched() and time.monotonic() < end:
        ex.spin_until_future_complete(Future(), timeout_sec=0.05)
    ex.spin_until_future_complete(Future(), timeout_sec=1.0)    # the same start-up grace as the simulator
    if not sim.matched():
        sys.exit("bench_bare: not every agent was discovered within 300 s")
    t0 = time.monotonic()
    while sim.k < ticks:
        sim.got, sim.future = set(), Future()
        sim.publish()
        while not sim.future.done():
            ex.spin_until_future_complete(sim.future, timeout_sec=0.5)
            if not sim.future.done():
                sim.publish(only=set(sim.names) - sim.got)    # a lost first message: resend, as the simulator does
        sim.k += 1
    wall = time.monotonic() - t0
    with open(report, "w") as f:
        json.dump({"robots": n, "ticks": ticks, "wall_time_s": wall, "ticks_per_s": ticks / wall}, f)
    sim.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
