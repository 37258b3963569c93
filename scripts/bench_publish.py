#!/usr/bin/env python3
"""What one DDS message costs here (a script, not a test: figures are printed, never asserted).

A publisher process sends a tick's bundle (``swarm_msgs/Bundle``, serialized once: ~3.3 kB, ten packets of 300 bytes,
as an agent process of five robots receives at 10 robots) to a subscriber process on the events executor, the QoS of
the lockstep traffic (reliable, KEEP_LAST 200) or best effort; ``--gap`` seconds between messages (0.002: a tick's
pace; 0: back to back). Printed: the publisher process's CPU per message (user + system of all its threads: rclpy,
rmw and Fast DDS's own, acknowledgements included) and the wall time of one ``publish`` call, median of ``--repeats``
blocks of ``--count`` messages.

Usage: scripts/bench_publish.py [--count 2000] [--repeats 3] [--gap 0.002] [--bytes 300]
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time


def subscriber(topic: str, best_effort: bool, seconds: float) -> None:
    import rclpy
    from rclpy.task import Future
    from swarm_msgs.msg import Bundle

    from swarm_ros_util import make_executor
    rclpy.init()
    node = rclpy.create_node("bench_publish_reader")
    node.create_subscription(Bundle, topic, lambda raw: None, qos(best_effort), raw=True)
    ex = make_executor("events")
    ex.add_node(node)
    ex.spin_until_future_complete(Future(), timeout_sec=seconds)


def qos(best_effort: bool):
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

    from swarm_ros_util import RELIABLE
    if not best_effort:
        return RELIABLE
    return QoSProfile(depth=RELIABLE.depth, history=HistoryPolicy.KEEP_LAST, reliability=ReliabilityPolicy.BEST_EFFORT)


def publisher(topic: str, best_effort: bool, o) -> tuple[float, float, int]:
    """-> (CPU us per message, wall us per publish call, the message's bytes), medians over the blocks."""
    import rclpy
    from swarm_msgs.msg import Bundle

    from swarm_core import bundles
    node = rclpy.create_node(f"bench_publish_writer_{'be' if best_effort else 'rel'}")
    pub = node.create_publisher(Bundle, topic, qos(best_effort))
    t0 = time.monotonic()
    while pub.get_subscription_count() < 1:
        if time.monotonic() - t0 > 30:
            sys.exit("bench_publish: the subscriber did not appear within 30 s")
        time.sleep(0.05)
    time.sleep(1.0)                                       # discovery settles both ways
    data = bundles.encode_bundle((1, 0), "g0", ["/fb0/proximity"] * 10, ["sensor_msgs/msg/LaserScan"] * 10,
                                 [b"x" * o.bytes] * 10)
    cpu, wall = [], []
    for _ in range(o.repeats):
        c0, spent = time.process_time(), 0.0
        for _ in range(o.count):
            a = time.perf_counter()
            pub.publish(data)
            spent += time.perf_counter() - a
            if o.gap and o.spin:
                end = time.perf_counter() + o.gap
                while time.perf_counter() < end:
                    pass
            elif o.gap:
                time.sleep(o.gap)
        cpu.append((time.process_time() - c0) / o.count * 1e6)
        wall.append(spent / o.count * 1e6)
    node.destroy_node()
    return statistics.median(cpu), statistics.median(wall), len(data)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--count", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--gap", type=float, default=0.002, help="seconds between two messages (0: back to back)")
    ap.add_argument("--bytes", type=int, default=300, help="bytes of each of the bundle's ten packets")
    ap.add_argument("--spin", action="store_true", help="wait the gap in a busy loop (the publisher's core never "
                                                        "idles) instead of sleeping")
    ap.add_argument("--reader", choices=("reliable", "best-effort"), help=argparse.SUPPRESS)
    o = ap.parse_args()
    topic = f"/bench_publish_{os.getpid() if o.reader is None else os.getppid()}"
    if o.reader:
        try:
            subscriber(topic, o.reader == "best-effort", 600.0)
        except Exception:  # noqa: BLE001 - ended by the publisher (SIGTERM): nothing to report
            pass
        return
    import rclpy
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")     # (the reader inherits both)
    os.environ.setdefault("ROS_DOMAIN_ID", str(60 + os.getpid() % 30))
    rclpy.init()
    for kind in ("reliable", "best-effort"):
        reader = subprocess.Popen([sys.executable, __file__, "--reader", kind])
        try:
            cpu, wall, size = publisher(topic, kind == "best-effort", o)
        finally:
            reader.terminate()
            reader.wait(20)
        print(f"{kind}: {cpu:.0f} us of CPU per message in the publishing process, {wall:.0f} us per publish call "
              f"(median of {o.repeats} x {o.count} messages of {size} bytes, {o.gap * 1000:g} ms apart)",
              flush=True)
    rclpy.shutdown()


if __name__ == "__main__":
    main()
