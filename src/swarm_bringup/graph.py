"""The launcher's look at the ROS graph of its domain (uses the launcher's rclpy node): is another run there, and
telling the recorder how this run ended."""
from __future__ import annotations

import json
import time

from swarm_ros_util import LATCHED, LAUNCHER_NODE, RUN_END_TOPIC

# node names of this project's graph: finding one on a domain means another run (or orphans of one) is there
SWARM_NODES = {"swarm_sim", "agent", "recorder", "oddrugs_planner", LAUNCHER_NODE, "swarm_replay"}


def graph_on_domain(node, seconds: float, settle: float = 1.0, longest: float = 6.0) -> tuple[list, list]:
    """The nodes seen on the node's domain, as (swarm graph nodes, others). Discovery is watched for at least
    ``seconds``, and on while it still finds something new (``settle`` s without news ends it), ``longest`` s at
    most: on a busy machine node names arrive well after the participants. A publisher of ``/swarm/state`` counts
    as a swarm graph even before its node's name is known."""
    from rclpy.executors import SingleThreadedExecutor
    ex = SingleThreadedExecutor(context=node.context)
    ex.add_node(node)
    start = time.monotonic()
    last_news = start
    seen: set = set()
    state_publishers = 0
    while True:
        ex.spin_once(timeout_sec=0.1)
        now = time.monotonic()
        names = {(ns.rstrip("/") + "/" + name) for name, ns in node.get_node_names_and_namespaces()}
        names.discard("/" + node.get_name())
        pubs = node.count_publishers("/swarm/state")
        if names - seen or pubs > state_publishers:
            last_news = now
        seen |= names
        state_publishers = max(state_publishers, pubs)
        if now - start >= longest or (now - start >= seconds and now - last_news >= settle):
            break
    ex.remove_node(node)
    swarm = sorted(n for n in seen if n.rsplit("/", 1)[-1] in SWARM_NODES)
    if state_publishers and not swarm:
        swarm = ["a publisher of /swarm/state"]
    return swarm, sorted(seen - set(swarm))


def foreign_simulator(node) -> bool:
    """A /swarm/state publisher on the domain before this run started its simulator: another run's."""
    return node.count_publishers("/swarm/state") > 0


def announce_end(node, reason: str, code: int, reader: bool, timeout: float = 3.0) -> None:
    """Tell the recorder how the run ended (latched /swarm/run_end); with ``reader``, wait (at most ``timeout``)
    until it has subscribed and acknowledged the message."""
    from rclpy.duration import Duration
    from std_msgs.msg import String
    pub = node.create_publisher(String, RUN_END_TOPIC, LATCHED)
    # sent once the simulator has exited (the launcher stops it first, the other nodes after)
    pub.publish(String(data=json.dumps({"end_reason": reason, "exit_code": code, "simulator_exited": True})))
    end = time.monotonic() + timeout
    while reader and time.monotonic() < end:
        if pub.get_subscription_count() and pub.wait_for_all_acked(Duration(nanoseconds=int(0.1 * 1e9))):
            return
        time.sleep(0.05)
