"""``swarm-record``: record every topic of the graph to one rosbag2-compatible MCAP file.

ros2 profile, ``cdr`` messages, ``ros2msg`` schemas with nested definitions, ``offered_qos_profiles`` and
``topic_type_hash`` channel metadata, chunked and indexed, with the statistics ``ros2 bag info`` reads. Messages are
taken raw (serialized CDR, never decoded). ``log_time`` is the receive time on the node clock (sim time with
``use_sim_time``, as ``ros2 bag record --use-sim-time``), ``publish_time`` the sender's source timestamp.
Ctrl-C or SIGTERM finishes the file; a killed recorder loses at most the chunk being written.
"""
from __future__ import annotations

import argparse
import importlib
import re
import sys
import time
from pathlib import Path

import rclpy
import yaml
from mcap.writer import CompressionType, Writer
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from .msgdefs import SchemaError, message_definition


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


class Recorder(Node):
    def __init__(self, path: str, **kw):
        super().__init__("recorder", **kw)
        self.declare_parameter("exclude", "^/parameter_events$")   # regex of topics not to record
        self.declare_parameter("discovery_period", 0.1)            # wall seconds between graph scans
        self.declare_parameter("chunk_size", 262144)               # bytes per MCAP chunk
        self.declare_parameter("metadata", "")                     # JSON stored in the bag's 'swarm_run' metadata
        self.exclude = re.compile(self.get_parameter("exclude").value or "(?!)")
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = open(self.path, "wb")
        self.writer = Writer(self._file, chunk_size=self.get_parameter("chunk_size").value,
                             compression=CompressionType.ZSTD)
        self.writer.start(profile="ros2", library="swarm_bringup.recorder (mcap python)")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._subs = []
        self.counts: dict[str, int] = {}
        self._skipped: set = set()
        self.wall_start = time.time()
        self.meta = self.get_parameter("metadata").value
        self._closed = False
        self._scan()
        # graph scans run on the wall clock: with use_sim_time there is no /clock before the simulator starts
        from rclpy.clock import Clock, ClockType
        self.create_timer(self.get_parameter("discovery_period").value, self._scan,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f"recording to {self.path}")

    def _scan(self):
        for topic, types in self.get_topic_names_and_types():
            if topic in self._channels or topic in self._skipped or self.exclude.search(topic):
                continue
            type_name = types[0]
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
            if type_name not in self._schemas:
                self._schemas[type_name] = self.writer.register_schema(type_name, "ros2msg", schema.encode())
            meta = {"offered_qos_profiles": qos_yaml(profiles)}
            hashes = {str(i.topic_type_hash) for i in infos if getattr(i, "topic_type_hash", None) is not None}
            if hashes:
                meta["topic_type_hash"] = str(next(iter(hashes)))
            cid = self.writer.register_channel(topic, "cdr", self._schemas[type_name], meta)
            self._channels[topic] = cid
            self.counts[topic] = 0
            self._subs.append(self.create_subscription(
                msg_type, topic, lambda data, info, c=cid, t=topic: self._on(c, t, data, info), qos, raw=True))

    def _on(self, cid, topic, data: bytes, info):
        if self._closed:
            return
        now = self.get_clock().now().nanoseconds
        sent = info.get("source_timestamp", now) if isinstance(info, dict) else now
        self.writer.add_message(cid, log_time=now, data=data, publish_time=sent, sequence=self.counts[topic])
        self.counts[topic] += 1

    def finish(self):
        if self._closed:
            return
        self._closed = True
        meta = {"wall_start": repr(self.wall_start), "wall_end": repr(time.time())}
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
    ap = argparse.ArgumentParser(prog="swarm-record", description="Record every topic to one MCAP file.")
    ap.add_argument("output", help="the .mcap file to write")
    opts = ap.parse_args(rest[1:])
    rclpy.init(args=argv)
    try:
        node = Recorder(opts.output)
    except OSError as exc:
        rclpy.try_shutdown()
        print(f"error: cannot write {opts.output}: {exc.strerror}", file=sys.stderr)
        sys.exit(2)
    _spin(node, rclpy.executors.SingleThreadedExecutor())


def _spin(node, executor):
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        node.finish()
        try:
            executor.shutdown(timeout_sec=1.0)
            node.destroy_node()
        except Exception:  # noqa: BLE001
            pass
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
