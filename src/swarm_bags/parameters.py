"""Every ROS parameter of the recorder node: {name: (default, description)} (pure: no rclpy)."""
from __future__ import annotations

NODE = {
    "exclude": ("^/parameter_events$", "regular expression of topics not to record"),
    "discovery_period": (0.1, "wall seconds between graph scans for new topics"),
    "chunk_size": (262144, "bytes per MCAP chunk"),
    "metadata": ("", "JSON stored in the bag's 'swarm_run' metadata (the launcher's run description)"),
    "bundled_topics": ([""], "per-robot topics that travel in lockstep bundles (/swarm/bundle/*): written from the "
                             "bundles' packets into their own channels (the same bytes), not subscribed; the bundle "
                             "topics themselves are not written (the launcher sets this)"),
    "report_every": (10, "ticks between reports of the last /swarm/state written on /swarm/recorded "
                         "(rosgraph_msgs/Clock); a lockstep simulator keeps within its recorder_window of them"),
    "stop_with_simulator": (True, "finish the bag when the simulator that was recorded leaves the graph, and when a "
                                  "new run's tick 0 appears: a recorder records only its own run"),
}


def table() -> dict:
    return dict(NODE)
