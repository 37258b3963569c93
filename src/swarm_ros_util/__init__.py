"""Small ROS 2 helpers shared by the nodes (QoS profiles, stamps, a clean main loop). Imports rclpy."""
from __future__ import annotations

import sys

import rclpy
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from swarm_core import memory
from swarm_core.units import s_to_stamp, stamp_to_s

# static data (payload outline, CoM): late joiners get the last message
LATCHED = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
# lockstep traffic: every message matters. A reliable KEEP_LAST writer drops a sample for a reader that has not
# acknowledged it once `depth` newer ones exist: 200 ticks of history let a reader (the recorder, a monitor) lag
# by a second or two on a busy machine without losing anything.
RELIABLE = QoSProfile(depth=200, history=HistoryPolicy.KEEP_LAST, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


def to_time_msg(t: float, msg=None):
    from builtin_interfaces.msg import Time
    msg = msg or Time()
    msg.sec, msg.nanosec = s_to_stamp(t)
    return msg


def from_time_msg(stamp) -> float:
    return stamp_to_s(stamp.sec, stamp.nanosec)


def tick_of(t: float, tick_period: float) -> int:
    """The tick a time stamp ``t`` [s] belongs to."""
    return int(round(t / tick_period))


def message_class(type_name: str):
    """The rclpy message class of 'pkg/msg/Type'."""
    import importlib
    pkg, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.{kind}"), name)


class Outlet:
    """One topic's publisher with its message adapter, chosen once at start-up: serialized CDR (``raw``, the
    unit's ``encode``) or rclpy message objects (its ``to_message``). ``unit``: a sensor or actuator unit
    (:mod:`swarm_core.sensors`, :mod:`swarm_core.actuators`)."""

    def __init__(self, node, unit, topic: str, raw: bool, qos=None):
        self.publisher = node.create_publisher(message_class(unit.MSG_TYPE), topic, qos or RELIABLE)
        self.topic = self.publisher.topic_name      # (rclpy's property asks rcl each time: this is read every tick)
        self._encode = unit.encode if raw else unit.to_message

    def publish(self, stamp, robot: str, value) -> None:
        self.publisher.publish(self._encode(stamp, robot, value))

    def get_subscription_count(self) -> int:
        return self.publisher.get_subscription_count()


def subscribe(node, unit, topic: str, callback, raw: bool, qos=None):
    """Subscribe to ``topic`` with ``unit``'s message adapter (serialized CDR when ``raw``, rclpy objects
    otherwise, chosen once); ``callback(stamp, value)`` gets the unit's named value. Bytes that are not the expected
    message are dropped with a throttled warning naming the topic."""
    from swarm_core.cdr import CdrError
    decode = unit.decode if raw else unit.from_message
    sub = None

    def on(msg):
        try:
            stamp, value = decode(msg)
        except CdrError as exc:
            node.get_logger().warning(f"{sub.topic_name}: dropped a malformed message ({exc})",
                                      throttle_duration_sec=5.0)
            return
        callback(stamp, value)
    sub = node.create_subscription(message_class(unit.MSG_TYPE), topic, on, qos or RELIABLE, raw=raw)
    return sub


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
    memory.settle()                 # the nodes are built: the tick loop's collector (swarm_core.memory)
    code = 0
    try:
        if loop is not None:
            code = loop() or 0
        elif type(executor).__name__ == "EventsExecutor":
            # its spin() busy-loops and ignores SIGTERM in this build: wait on a future that never completes,
            # in bounded slices, so that shutdown (Ctrl-C, SIGTERM) is noticed
            from rclpy.task import Future
            never = Future()
            while rclpy.ok():
                executor.spin_until_future_complete(never, timeout_sec=0.5)
        else:
            executor.spin()
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok():
            raise
        # shut down by a signal (SIGTERM when the launcher dies, Ctrl-C) while a callback or the tick loop was still
        # publishing: the context is gone, so that call raised; the run is over, not broken (no traceback)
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


class ParameterError(ValueError):
    pass


def declare(node, name: str, default, description: str = "", read_only: bool = True):
    """Declare a parameter (with its description; read-only, since the nodes read their parameters once) and return
    its value. Integers are accepted where a float is expected (``duration:=30``); any other type mismatch raises
    :class:`ParameterError` naming the parameter, the expected and the given type."""
    from rcl_interfaces.msg import ParameterDescriptor
    from rclpy.exceptions import InvalidParameterTypeException
    is_float = isinstance(default, float)
    is_float_list = isinstance(default, list) and default and isinstance(default[0], float)
    desc = ParameterDescriptor(description=description, dynamic_typing=bool(is_float or is_float_list),
                               read_only=read_only)
    try:
        value = node.declare_parameter(name, default, desc).value
    except InvalidParameterTypeException as exc:
        raise ParameterError(f"parameter '{name}': expected {type(default).__name__}, got {exc}") from None
    if is_float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(f"parameter '{name}' must be a number, got {value!r}")
        return float(value)
    if is_float_list:
        try:
            return [float(v) for v in value]
        except (TypeError, ValueError):
            raise ParameterError(f"parameter '{name}' must be a list of numbers, got {value!r}") from None
    if isinstance(default, bool) and not isinstance(value, bool):
        raise ParameterError(f"parameter '{name}' must be true or false, got {value!r}")
    if isinstance(default, int) and not isinstance(default, bool) and (isinstance(value, bool) or not isinstance(value, int)):
        raise ParameterError(f"parameter '{name}' must be an integer, got {value!r}")
    return value


def declare_table(node, table: dict, node_label: str | None = None) -> dict:
    """Declare every parameter of ``table`` ({name: (default, description)}) and return {name: value}; first check
    that every override given to the node (``-p``, parameter files) is a known name (one line naming the closest
    valid one otherwise)."""
    from swarm_core.parameters import ParameterNameError, check_overrides
    try:
        check_overrides(node_label or node.get_fully_qualified_name(), table, node._parameter_overrides)
    except ParameterNameError as exc:
        raise ParameterError(str(exc)) from None
    return {name: declare(node, name, default, doc) for name, (default, doc) in table.items()}


PARAMETERS_TOPIC = "/swarm/parameters"
RUN_END_TOPIC = "/swarm/run_end"     # the launcher's end of a run (std_msgs/String JSON, latched)
# a recorder's progress (rosgraph_msgs/Clock: the stamp of the last /swarm/state it wrote); a lockstep simulator
# keeps within recorder_window ticks of it (swarm_sim.lockstep.RecorderGate)
RECORDED_TOPIC = "/swarm/recorded"
LAUNCHER_NODE = "swarm_launch"       # the launcher's own node: while it is in the graph, it will announce the end


def parameter_help(table: dict) -> str:
    """The parameters of a node for its --help: name, default, description."""
    lines = ["ROS parameters (--ros-args -p NAME:=VALUE, or --params-file FILE):"]
    for name, (default, doc) in table.items():
        lines.append(f"  {name} (default {default!r}): {doc}")
    return "\n".join(lines)


def publish_parameters(node):
    """Publish the node's effective parameters once, latched, on ``/swarm/parameters`` (std_msgs/String, JSON
    ``{"node": name, "parameters": {...}}``): the recorder keeps them in the bag's metadata. Returns the publisher
    (keep it: a latched message lives as long as its publisher)."""
    import json
    import math

    from std_msgs.msg import String

    def plain(v):
        if isinstance(v, float):
            return v if math.isfinite(v) else None
        if isinstance(v, (list, tuple)) or type(v).__name__ == "array":
            return [plain(x) for x in v]
        return v
    values = {name: plain(p.value) for name, p in sorted(node._parameters.items())}
    pub = node.create_publisher(String, PARAMETERS_TOPIC, LATCHED)
    pub.publish(String(data=json.dumps({"node": node.get_fully_qualified_name(), "parameters": values},
                                       default=str)))
    return pub


def call_service(client, request, executor, timeout: float | None = None, wait: float = 5.0, grace: float = 0.5,
                 solve_time: float | None = None):
    """Call a service and wait for the answer; returns (response or None, reason).

    ``wait_for_service`` can report a server before that server has matched this client's response reader, and the
    first answer is then lost: so after discovery it waits ``grace`` seconds, and if no answer came when one is
    overdue it sends the request once more, still taking the first answer should it come later. With the server's
    expected work ``solve_time`` [s] (a planner's time limit), the answer is overdue after ``1.1 solve_time + 5 s``
    and the call gives up after ``1.1 solve_time + 15 s`` (``timeout`` overrides that), so a long solve is never
    sent twice while it runs; without it, the resend comes at half the timeout."""
    import time

    from rclpy.task import Future
    if timeout is None:
        timeout = 1.1 * (solve_time or 0.0) + 15.0
    overdue = min(timeout, 1.1 * solve_time + 5.0) if solve_time is not None else timeout / 2
    if not client.wait_for_service(timeout_sec=wait):
        return None, "unavailable"
    executor.spin_until_future_complete(Future(), timeout_sec=grace)
    start = time.monotonic()
    futures = [client.call_async(request)]
    try:
        while True:
            for fut in futures:
                if fut.done() and fut.result() is not None:
                    return fut.result(), ""
            elapsed = time.monotonic() - start
            if elapsed >= timeout:
                return None, f"no answer within {timeout:.0f} s"
            if len(futures) == 1 and elapsed >= overdue:
                futures.append(client.call_async(request))
            executor.spin_once(timeout_sec=min(0.1, max(0.0, timeout - elapsed)))
    finally:
        for fut in futures:
            if not fut.done():
                client.remove_pending_request(fut)
