"""ROS node of the Foxglove live view (``swarm-launch --foxglove [PORT]``, started by the launcher beside the recorder).

It subscribes to the view topics (:data:`swarm_view.foxglove_view.VIEW_TOPICS`) as serialized messages and
forwards the bytes, with each topic's ROS 2 schema, through the channels of :mod:`swarm_view.foxglove_view`. With
``--wait-viewer`` (the launcher's ``--wait-subscribers``) it subscribes to ``/swarm/state`` only once a viewer has
subscribed to a channel, and the simulator (which waits for that many readers of ``/swarm/state`` before tick 0)
waits for the viewer.
"""
from __future__ import annotations

import argparse
import sys
import time

import rclpy
import rclpy.utilities
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from swarm_core.msgdefs import SchemaError, message_definition
from swarm_ros_util import LATCHED, RELIABLE, message_class

from .foxglove_view import BRIDGE_NODE, DEFAULT_PORT, LATCHED_TOPICS, channel, selected, start_server

STATE_TOPIC = "/swarm/state"


class Bridge(Node):
    def __init__(self, viewers, wait_viewer: bool):
        super().__init__(BRIDGE_NODE)
        self.viewers, self.wait_viewer = viewers, wait_viewer
        self.channels, self.subs = {}, []
        self._viewer_at = 0.0
        # on the wall clock: with use_sim_time there is no /clock before the simulator's tick 0
        self.create_timer(0.2, self._scan, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._scan()

    def _view_ready(self) -> bool:
        """A viewer has subscribed, and every view topic's subscription has its publisher (10 s at most)."""
        if not self.viewers.first.is_set():
            return False
        self._viewer_at = self._viewer_at or time.monotonic()
        return all(s.get_publisher_count() > 0 for s in self.subs) or time.monotonic() - self._viewer_at > 10.0

    def _scan(self):
        for topic, types in self.get_topic_names_and_types():
            if topic in self.channels or not selected(topic) or not types:
                continue
            if topic == STATE_TOPIC and self.wait_viewer and not self._view_ready():
                # the simulator waits for this reader: it comes with the viewer, once every other view topic's
                # subscription is matched to its publisher (else a short run can end before the first scene
                # reaches the viewer)
                continue
            try:
                schema = message_definition(types[0]).encode()
                cls = message_class(types[0])
            except (SchemaError, ImportError, AttributeError, ValueError) as exc:
                self.get_logger().warning(f"not serving {topic} ({types[0]}): {exc}")
                self.channels[topic] = None
                continue
            ch = channel(topic, types[0], schema)
            self.channels[topic] = ch
            qos = LATCHED if topic in LATCHED_TOPICS else RELIABLE
            self.subs.append(self.create_subscription(
                cls, topic, lambda data, c=ch: c.log(data, log_time=time.time_ns()), qos, raw=True))


def run(port: int, wait_viewer: bool) -> int:
    rclpy.init()
    server, viewers = start_server(port, "swarm-launch")
    print(f"Foxglove: open ws://127.0.0.1:{server.port} in the Foxglove app", flush=True)
    node = Bridge(viewers, wait_viewer)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        server.stop()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="swarm-foxglove", description="Serve the running graph's view topics to the "
                                 "Foxglove app (started by swarm-launch --foxglove).")
    ap.add_argument("--port", type=int, default=DEFAULT_PORT)
    ap.add_argument("--wait-viewer", action="store_true",
                    help="subscribe to /swarm/state only once a viewer has subscribed (the simulator then waits)")
    o = ap.parse_args(rclpy.utilities.remove_ros_args(sys.argv if argv is None else argv)[1:])
    return run(o.port, o.wait_viewer)


if __name__ == "__main__":
    sys.exit(main())
