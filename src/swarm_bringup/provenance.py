"""What a run is and where it may go: the domain check, the run's description stored in its bag (command line,
version, seed, domain), the announcement of its end, and the launcher's checks of capacity and paths.
The graph parts use the launcher's rclpy node; the rest is pure."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

# node names of this project's graph: finding one on a domain means another run (or orphans of one) is there
SWARM_NODES = {"swarm_sim", "agent", "recorder", "oddrugs_planner", "swarm_launch", "swarm_replay"}
RUN_END_TOPIC = "/swarm/run_end"


class UsageError(ValueError):
    """A bad argument or a refusal: one line, exit 2."""


def version() -> str:
    """``git describe`` of the source tree when it is a checkout, else the installed package's version."""
    src = Path(__file__).resolve().parents[2]
    try:
        out = subprocess.run(["git", "-C", str(src), "describe", "--always", "--dirty", "--tags"],
                             capture_output=True, text=True, timeout=5)
        if out.returncode == 0 and out.stdout.strip():
            return out.stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        pass
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as pkg_version
    try:
        return pkg_version("swarm-transport")
    except PackageNotFoundError:
        return "unknown"


def run_metadata(opts, domain: int) -> str:
    """The run's description, as stored in the bag's metadata (JSON)."""
    d = {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(opts).items()}
    d.update(command=" ".join([Path(sys.argv[0]).name, *sys.argv[1:]]), version=version(), domain_id=domain,
             started=time.strftime("%Y-%m-%dT%H:%M:%S%z"))
    return json.dumps(d, default=str)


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

    from swarm_ros_util import LATCHED
    pub = node.create_publisher(String, RUN_END_TOPIC, LATCHED)
    pub.publish(String(data=json.dumps({"end_reason": reason, "exit_code": code})))
    end = time.monotonic() + timeout
    while reader and time.monotonic() < end:
        if pub.get_subscription_count() and pub.wait_for_all_acked(Duration(nanoseconds=int(0.1 * 1e9))):
            return
        time.sleep(0.05)


def footbots_that_fit(payload) -> int:
    """How many foot-bots fit round ``payload`` touching it, 2R + 1 cm apart (the planner's own count)."""
    from oddrugs_planner import grasp
    centres, _ = grasp.candidates(payload.vertices, grasp.DEFAULT_RADIUS, grasp.DEFAULT_CLEARANCE,
                                  count=grasp.DENSE_CANDIDATES)
    return len(grasp.greedy_fit(centres, grasp.spacing_for(grasp.DEFAULT_RADIUS, grasp.DEFAULT_CLEARANCE)))


def check_writable(bag: Path) -> None:
    """The bag's folder can be made and written to (a clear error before anything starts, not a traceback)."""
    try:
        bag.parent.mkdir(parents=True, exist_ok=True)
        existed = bag.exists()
        with open(bag, "ab"):
            pass
        if not existed:
            os.unlink(bag)
    except OSError as exc:
        raise UsageError(f"--record {bag}: cannot write there ({exc.strerror})") from None
