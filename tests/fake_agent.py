"""A stand-in agent for simulator tests: answers every tick of the given robots with a fixed twist.

Usage: fake_agent.py ROBOT[:STOP_TICK][+cmd] ... ; a robot with STOP_TICK goes silent from that tick on; one with
+cmd answers like a foreign controller (geometry_msgs/TwistStamped on cmd_vel) instead of an agent's Actuation.
Prints one line per robot at the end: the ticks it received, and the last /swarm/state.
"""
import sys

import rclpy
from geometry_msgs.msg import TwistStamped
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import LaserScan
from swarm_msgs.msg import Actuation, RangeAndBearing, SwarmState

rclpy.init()
node = rclpy.create_node("fake_agent")
qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
robots = {}
foreign = set()
for arg in sys.argv[1:]:
    if arg.endswith("+cmd"):
        arg = arg[:-4]
        foreign.add(arg.partition(":")[0])
    name, _, stop = arg.partition(":")
    robots[name] = int(stop) if stop else None
ticks = {n: [] for n in robots}
last_state = []


def make(name):
    out = node.create_publisher(TwistStamped, f"/{name}/cmd_vel", qos) if name in foreign else \
        node.create_publisher(Actuation, f"/{name}/actuation", qos)
    got = {}

    def on(kind, msg):
        k = round((msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9) * 10)
        got.setdefault(k, set()).add(kind)
        if got[k] == {"prox", "rab"}:
            if robots[name] is not None and k >= robots[name]:
                return
            if not ticks[name] or ticks[name][-1] != k:
                ticks[name].append(k)
            c = TwistStamped() if name in foreign else Actuation()
            c.header.stamp = msg.header.stamp
            c.twist.linear.x = 0.05
            if name not in foreign:
                c.rab_data = list(b"hi" + name.encode())
            out.publish(c)

    node.create_subscription(LaserScan, f"/{name}/proximity", lambda m: on("prox", m), qos)
    node.create_subscription(RangeAndBearing, f"/{name}/rab", lambda m: on("rab", m), qos)


for n in robots:
    make(n)
node.create_subscription(SwarmState, "/swarm/state", lambda m: last_state.append(m), qos)
try:
    rclpy.spin(node)
except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
    pass
for n, t in ticks.items():
    print(f"TICKS {n} {t[0] if t else -1} {t[-1] if t else -1} {len(t)} {int(all(b - a == 1 for a, b in zip(t, t[1:])))}")
if last_state:
    s = last_state[-1]
    print(f"STATE tick={s.tick} failed={list(s.failed)} x0={s.poses[0].x:.4f} first_x0={last_state[0].poses[0].x:.4f}")
sys.stdout.flush()
