"""Small ROS 2 helpers shared by the nodes (QoS profiles, stamps, a clean main loop). Imports rclpy."""
from __future__ import annotations

import sys

import rclpy
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from swarm_core.units import s_to_stamp, stamp_to_s

# static data (payload outline, CoM): late joiners get the last message
LATCHED = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
# lockstep traffic: every message matters
RELIABLE = QoSProfile(depth=10, history=HistoryPolicy.KEEP_LAST, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


def to_time_msg(t: float, msg=None):
    from builtin_interfaces.msg import Time
    msg = msg or Time()
    msg.sec, msg.nanosec = s_to_stamp(t)
    return msg


def from_time_msg(stamp) -> float:
    return stamp_to_s(stamp.sec, stamp.nanosec)


def tick_of(stamp, tick_period: float) -> int:
    return int(round(from_time_msg(stamp) / tick_period))


def make_executor(kind: str, context=None):
    """'single' (rclpy's SingleThreadedExecutor) or 'events' (rclpy's EventsExecutor, faster, experimental)."""
    if kind == "events":
        from rclpy.experimental import EventsExecutor
        return EventsExecutor(context=context)
    if kind in ("single", "default"):
        return rclpy.executors.SingleThreadedExecutor(context=context)
    if kind == "multi":
        return rclpy.executors.MultiThreadedExecutor(context=context)
    raise ValueError(f"unknown executor {kind!r}; choose single, multi or events")


def run_nodes(nodes, executor, loop=None) -> int:
    """Spin ``nodes`` (or call ``loop()`` which spins itself) until shutdown; Ctrl-C and SIGTERM end it cleanly."""
    for n in nodes:
        executor.add_node(n)
    code = 0
    try:
        if loop is not None:
            code = loop() or 0
        else:
            executor.spin()
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        for n in nodes:
            try:
                executor.remove_node(n)
                n.destroy_node()
            except Exception:  # noqa: BLE001 - tearing down after shutdown
                pass
        try:
            executor.shutdown(timeout_sec=1.0)
        except Exception:  # noqa: BLE001
            pass
        rclpy.try_shutdown()
    return code


def fail(message: str, code: int = 2):
    """Print a one-line error for a bad command line or parameter and exit (no traceback)."""
    print(f"error: {message}", file=sys.stderr)
    sys.exit(code)
