"""``swarm-record``: record every topic of the graph to one rosbag2-compatible MCAP file.

ros2 profile, ``cdr`` messages, ``ros2msg`` schemas with nested definitions, ``offered_qos_profiles`` and
``topic_type_hash`` channel metadata, chunked and indexed, with the statistics ``ros2 bag info`` reads. Messages are
taken raw (serialized CDR, never decoded). ``log_time`` is the receive time on the node clock (sim time with
``use_sim_time``, as ``ros2 bag record --use-sim-time``), ``publish_time`` the wall clock on arrival (rosbag2: the
sender's source timestamp; rclpy's events executor gives no message info, and the two differ by the delivery).
Ctrl-C or SIGTERM finishes the file; a killed recorder loses at most the chunk being written.
"""
from __future__ import annotations

import argparse
import importlib
import json
import re
import sys
import time
from pathlib import Path

import rclpy
import yaml
from mcap.writer import CompressionType, Writer
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message

from swarm_core.msgdefs import SchemaError, message_definition
from swarm_ros_util import (
    LAUNCHER_NODE,
    PARAMETERS_TOPIC,
    RECORDED_TOPIC,
    RUN_END_TOPIC,
    ParameterError,
    declare_table,
    fail,
    parameter_help,
)

from .parameters import table


def import_type(type_name: str):
    pkg, kind, name = type_name.split("/")
    mod = importlib.import_module(f"{pkg}.{kind}")
    if kind == "srv" and name.endswith("_Event"):
        return getattr(mod, name[: -len("_Event")]).Event
    return getattr(mod, name)


def _duration(d) -> dict:
    """A QoS duration as rosbag2 writes it; unset and infinite both as its 'infinite' value."""
    ns = d.nanoseconds if hasattr(d, "nanoseconds") else 0
    if ns <= 0 or ns >= 2**63 - 1:
        return {"sec": 2147483647, "nsec": 4294967295}
    return {"sec": ns // 10**9, "nsec": ns % 10**9}


def qos_yaml(profiles) -> str:
    """The publishers' QoS as rosbag2 writes them in ``offered_qos_profiles`` (a YAML list)."""
    names = {1: "reliable", 2: "best_effort"}
    items = [{"history": "keep_all" if q.history == HistoryPolicy.KEEP_ALL else "keep_last",
              "depth": int(q.depth),
              "reliability": names.get(int(q.reliability), "reliable"),
              "durability": "transient_local" if q.durability == DurabilityPolicy.TRANSIENT_LOCAL else "volatile",
              "deadline": _duration(q.deadline),
              "lifespan": _duration(q.lifespan),
              "liveliness": "automatic",
              "liveliness_lease_duration": _duration(q.liveliness_lease_duration),
              "avoid_ros_namespace_conventions": False} for q in profiles]
    return yaml.safe_dump(items, sort_keys=False, default_flow_style=None).rstrip("\n")


STATE_TOPIC = "/swarm/state"
BUNDLE_TYPE = "swarm_msgs/msg/Bundle"
SIM_GONE_GRACE = 2.0                   # [s] after the simulator left: wait this long for the run's end, then finish
QUIET = 0.5                            # [s] ... but only once nothing has arrived for this long (the backlog is in)
DRAIN_MAX = 60.0                       # [s] longest drain of a backlog after the simulator left


class Recorder(Node):
    def __init__(self, path: str, **kw):
        super().__init__("recorder", **kw)
        p = declare_table(self, table())
        try:
            self.exclude = re.compile(p["exclude"] or "(?!)")
        except re.error as exc:
            raise ParameterError(f"parameter 'exclude' is not a regular expression: {exc}") from None
        if p["chunk_size"] <= 0 or p["discovery_period"] <= 0:
            raise ParameterError("parameters 'chunk_size' and 'discovery_period' must be positive")
        self.stop_with_simulator = p["stop_with_simulator"]
        self.bundled = {t for t in p["bundled_topics"] if t}
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = open(self.path, "wb")
        self.writer = Writer(self._file, chunk_size=p["chunk_size"], compression=CompressionType.ZSTD)
        self.writer.start(profile="ros2", library="swarm_bags.recorder (mcap python)")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._subs = []
        self.counts: dict[str, int] = {}
        self._skipped: set = set()
        self.wall_start = time.time()
        self.meta = p["metadata"]
        self._closed = False
        self.parameters: dict = {}        # node -> its effective parameters (from /swarm/parameters)
        self.run_end: dict | None = None  # the launcher's announcement (from /swarm/run_end)
        self.stop_reason = ""             # why the recorder stopped by itself
        self.stop_requested = False
        self._last_tick = None
        self._sim_seen = False
        self._last_msg = time.monotonic()
        self._sim_gone = None
        # progress, for a lockstep simulator that must not run away from this recorder (swarm_sim.lockstep
        # .RecorderGate): the stamp of the last /swarm/state written, every report_every ticks and when idle
        from rosgraph_msgs.msg import Clock as ClockMsg
        self.report_every = p["report_every"]
        self._progress_pub = self.create_publisher(
            ClockMsg, RECORDED_TOPIC, QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                                                 reliability=ReliabilityPolicy.RELIABLE))
        self._progress = ClockMsg()
        self._written_stamp = None        # the last /swarm/state written: (tick, raw stamp)
        self._reported_tick = None
        self._scan()
        # graph scans run on the wall clock: with use_sim_time there is no /clock before the simulator starts
        from rclpy.clock import Clock, ClockType
        self.create_timer(p["discovery_period"], self._scan, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.create_timer(0.05, self._report_progress, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f"recording to {self.path}")

    def _watch_simulator(self):
        """A recorder records only its own run: once the simulator it recorded has left the graph, wait a moment
        for the last messages and the launcher's end of the run, then finish."""
        if not self.stop_with_simulator or self.stop_requested:
            return
        if self.run_end is not None and self.run_end.get("simulator_exited") and \
                time.monotonic() - self._last_msg >= QUIET:
            # the launcher says the simulator has exited: nothing more will come once the backlog is in (a killed
            # simulator would stay in the graph until DDS declares it lost, about 20 s later)
            self.stop_reason = self.stop_reason or "the simulator exited"
            self.stop_requested = True
            return
        if self.count_publishers(STATE_TOPIC):
            self._sim_seen, self._sim_gone = True, None
        elif self._sim_seen:
            now = time.monotonic()
            self._sim_gone = self._sim_gone or now
            gone, quiet = now - self._sim_gone, now - self._last_msg
            # a recorder behind the run (a loaded machine) still has messages queued: record them all first; a
            # launcher still in the graph will announce the end (it stops the simulator first): wait for its word
            grace = gone >= SIM_GONE_GRACE and not self._launcher_present()
            if (quiet >= QUIET and (grace or (self.run_end is not None and gone >= 0.3))) or gone >= DRAIN_MAX:
                self.stop_reason = self.stop_reason or "the simulator left the graph"
                self.stop_requested = True

    def _report_progress(self):
        """Say the last tick written, if it is newer than the last said."""
        w = self._written_stamp
        if w is None or w[0] == self._reported_tick or self._closed:
            return
        self._reported_tick = w[0]
        self._progress.clock.sec, self._progress.clock.nanosec = w[1]
        self._progress_pub.publish(self._progress)

    def _launcher_present(self) -> bool:
        return any(name == LAUNCHER_NODE for name, _ in self.get_node_names_and_namespaces())

    def _scan(self):
        self._watch_simulator()
        for topic, types in self.get_topic_names_and_types():
            if topic in self._channels or topic in self._skipped or self.exclude.search(topic) or \
                    topic in self.bundled:
                continue
            type_name = types[0]
            if type_name == BUNDLE_TYPE and self.bundled:
                self._skipped.add(topic)      # read, not written: its packets go to the robots' own channels
                self._subs.append(self.create_subscription(
                    import_type(type_name), topic, self._on_bundle,
                    QoSProfile(depth=1000, history=HistoryPolicy.KEEP_LAST, reliability=ReliabilityPolicy.RELIABLE),
                    raw=True))
                continue
            try:
                msg_type = import_type(type_name)
                schema = message_definition(type_name)
            except (ImportError, AttributeError, SchemaError, ValueError) as exc:
                self._skipped.add(topic)
                self.get_logger().warning(f"not recording {topic} ({type_name}): {exc}")
                continue
            infos = self.get_publishers_info_by_topic(topic)
            if not infos:
                continue          # only subscribers so far: its QoS (latched?) is known once a publisher appears
            profiles = [i.qos_profile for i in infos]
            latched = any(q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in profiles)
            best_effort = profiles and all(q.reliability == ReliabilityPolicy.BEST_EFFORT for q in profiles)
            qos = QoSProfile(depth=1000 if not latched else 10, history=HistoryPolicy.KEEP_LAST,
                             reliability=ReliabilityPolicy.BEST_EFFORT if best_effort else ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
            cid = self._channel(topic, type_name, schema, infos)
            self._subs.append(self.create_subscription(
                msg_type, topic, lambda data, c=cid, t=topic: self._on(c, t, data), qos, raw=True))

    def _channel(self, topic: str, type_name: str, schema: str, infos) -> int:
        """Register ``topic``'s channel as rosbag2 does: its schema and its publishers' QoS and type hash."""
        if type_name not in self._schemas:
            self._schemas[type_name] = self.writer.register_schema(type_name, "ros2msg", schema.encode())
        meta = {"offered_qos_profiles": qos_yaml([i.qos_profile for i in infos])}
        hashes = {str(i.topic_type_hash) for i in infos if getattr(i, "topic_type_hash", None) is not None}
        if hashes:
            meta["topic_type_hash"] = str(next(iter(hashes)))
        cid = self.writer.register_channel(topic, "cdr", self._schemas[type_name], meta)
        self._channels[topic] = cid
        self.counts[topic] = 0
        return cid

    def _on_bundle(self, data: bytes):
        """A lockstep bundle: each packet into its robot's own channel, as if recorded off that topic."""
        if self._closed or self.stop_requested:
            return
        from swarm_core.bundles import decode_bundle
        from swarm_core.cdr import CdrError
        try:
            _, _, packets = decode_bundle(data)
        except CdrError as exc:
            self.get_logger().warning(f"dropped a malformed bundle ({exc})", throttle_duration_sec=5.0)
            return
        now = self.get_clock().now().nanoseconds, time.time_ns()      # (one reading of the clocks per bundle)
        for topic, type_name, raw in packets:
            cid = self._channels.get(topic)
            if cid is None:
                if topic not in self.bundled:
                    continue                  # only the topics the launcher said travel in bundles
                try:
                    schema = message_definition(type_name)
                except (SchemaError, ValueError) as exc:
                    self._skipped.add(topic)
                    self.get_logger().warning(f"not recording {topic} ({type_name}): {exc}")
                    continue
                cid = self._channel(topic, type_name, schema, self.get_publishers_info_by_topic(topic))
            self._on(cid, topic, raw, now)

    def _on(self, cid, topic, data: bytes, now=None):
        if self._closed or self.stop_requested:
            return
        self._last_msg = time.monotonic()
        if topic == STATE_TOPIC:
            from swarm_core.cdr import CdrError, header_stamp, swarm_state_tick
            try:
                tick, stamp = swarm_state_tick(data), header_stamp(data)
            except CdrError:
                tick = stamp = None
            if tick == 0 and self._last_tick is not None and self.stop_with_simulator:
                # another run's first tick on this domain: not ours
                self.stop_reason = "a second tick 0 arrived (another run on this domain); stopped recording"
                self.stop_requested = True
                self.get_logger().warning(self.stop_reason)
                return
            self._last_tick = tick if tick is not None else self._last_tick
            if tick is not None:
                self._written_stamp = (tick, stamp)
                if self._reported_tick is None or tick - self._reported_tick >= self.report_every:
                    self._report_progress()
        elif topic == PARAMETERS_TOPIC or topic == RUN_END_TOPIC:
            from std_msgs.msg import String
            try:
                d = json.loads(deserialize_message(data, String).data)
            except ValueError:
                d = None
            if isinstance(d, dict) and topic == PARAMETERS_TOPIC and "node" in d:
                self.parameters[str(d["node"])] = d.get("parameters", {})
            elif isinstance(d, dict) and topic == RUN_END_TOPIC:
                self.run_end = d
        # log_time: the node's clock (sim time); publish_time: the wall clock when it arrived here (rosbag2 writes
        # the sender's source timestamp; rclpy's events executor, which this recorder needs to keep up, gives no
        # message info: the two differ by the delivery, well under a millisecond on one host)
        log, wall = now or (self.get_clock().now().nanoseconds, time.time_ns())
        self.writer.add_message(cid, log_time=log, data=data, publish_time=wall, sequence=self.counts[topic])
        self.counts[topic] += 1

    def end_reason(self) -> str:
        """How the run ended: the launcher's word when it announced the end, else what the recorder saw."""
        if self.run_end is not None:
            return str(self.run_end.get("end_reason", "unknown"))
        if self.stop_reason:
            return self.stop_reason + " (no end announced by a launcher)"
        return "the recorder was stopped before the end of the run was announced"

    def finish(self):
        if self._closed:
            return
        self._closed = True
        self.parameters.setdefault(self.get_fully_qualified_name(),
                                   {n: p.value for n, p in sorted(self._parameters.items())})
        meta = {"wall_start": repr(self.wall_start), "wall_end": repr(time.time()), "end_reason": self.end_reason(),
                "parameters": json.dumps(self.parameters, sort_keys=True)}
        if self.meta:
            meta["run"] = self.meta
        self.writer.add_metadata("swarm_run", meta)
        self.writer.finish()
        self._file.close()
        total = sum(self.counts.values())
        self.get_logger().info(f"wrote {total} messages on {len(self.counts)} topics to {self.path}")


def main(args=None):
    argv = sys.argv if args is None else args
    rest = rclpy.utilities.remove_ros_args(argv)
    ap = argparse.ArgumentParser(prog="swarm-record", description="Record every topic to one MCAP file.",
                                 epilog=parameter_help(table()), formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("output", help="the .mcap file to write")
    opts = ap.parse_args(rest[1:])
    rclpy.init(args=argv)
    try:
        node = Recorder(opts.output)
    except OSError as exc:
        rclpy.try_shutdown()
        fail(f"swarm-record: cannot write {opts.output}: {exc.strerror}")
    except ParameterError as exc:
        rclpy.try_shutdown()
        fail(f"swarm-record: {exc}")
    # the events executor, in slices: a SingleThreadedExecutor's spin_once per message cost the recorder ~7 ms of
    # CPU a tick at 10 robots (bench_sim), as much as the simulator
    from swarm_ros_util import make_executor
    _spin(node, make_executor("events"))


def _spin(node, executor):
    executor.add_node(node)
    try:
        from rclpy.task import Future
        never = Future()
        while rclpy.ok() and not node.stop_requested:
            executor.spin_until_future_complete(never, timeout_sec=0.1)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        node.finish()
        try:
            executor.shutdown(timeout_sec=1.0)
            node.destroy_node()
        except Exception:  # noqa: BLE001 - tearing down after shutdown
            pass
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
