"""The lockstep bundle transport on the graph (swarm_core.bundles has the contract): one ``swarm_msgs/Bundle`` per
tick and direction between the simulator and an agent process, its packets the per-robot messages' exact bytes."""
from __future__ import annotations

from swarm_core import bundles
from swarm_core.cdr import CdrError

from . import RELIABLE


class BundleLink:
    """One end of a group's pair of bundle topics: ``send`` publishes packets as one Bundle on ``out_topic``; every
    Bundle arriving on ``in_topic`` is handed packet by packet to ``deliver(topic, type, data)``, then ``after()``
    (if given) runs once. Malformed bundles are dropped with a throttled warning naming the topic."""

    def __init__(self, node, group: str, out_topic: str, in_topic: str, deliver, after=None, qos=None):
        from swarm_msgs.msg import Bundle
        self.node, self.group = node, group
        self.publisher = node.create_publisher(Bundle, out_topic, qos or RELIABLE)
        self._deliver, self._after = deliver, after
        self.subscription = node.create_subscription(Bundle, in_topic, self._on, qos or RELIABLE, raw=True)

    def send(self, stamp, packets) -> None:
        """``packets``: (topic, type, bytes) of one tick (sent even when empty only if asked: nothing to say)."""
        if packets:
            topics, types, data = zip(*packets)
            self.publisher.publish(bundles.encode_bundle(stamp, self.group, topics, types, data))

    def hello(self) -> None:
        """An empty bundle: 'every reader I wait for has matched my publisher' (the start-up handshake)."""
        self.publisher.publish(bundles.encode_bundle((0, 0), self.group, (), (), ()))

    def _on(self, raw: bytes) -> None:
        try:
            _, _, packets = bundles.decode_bundle(raw)
        except CdrError as exc:
            self.node.get_logger().warning(f"{self.subscription.topic_name}: dropped a malformed bundle ({exc})",
                                           throttle_duration_sec=5.0)
            return
        for topic, type_name, data in packets:
            self._deliver(topic, type_name, data)
        if self._after is not None:
            self._after()


def split_topic(topic: str) -> tuple[str, str]:
    """'/fb3/proximity' -> ('fb3', 'proximity')."""
    _, robot, name = topic.rsplit("/", 2) if topic.count("/") >= 2 else ("", "", topic)
    return robot, name
