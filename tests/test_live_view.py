"""The launcher's live view (swarm_bringup.live) keeps each robot's latest heartbeat as bytes and decodes it only when
a progress line reads it: what the line says is what the latest heartbeats said."""
import argparse

from rclpy.serialization import serialize_message
from swarm_msgs.msg import AgentStatus

from swarm_bringup.live import Live, progress_line


def heartbeat(robot: str, ready: bool) -> bytes:
    m = AgentStatus()
    m.header.frame_id = f"{robot}/base_link"
    m.robot, m.ready, m.state_name = robot, ready, "READY" if ready else "APPROACH"
    return serialize_message(m)


def test_the_progress_line_counts_the_latest_heartbeat_of_each_robot():
    live = Live()
    for raw in (heartbeat("fb0", True), heartbeat("fb1", False), heartbeat("fb2", True), b"not a message",
                heartbeat("fb2", False)):
        live.heard_status(raw)
    assert live.status == {} and sorted(live.status_raw) == ["fb0", "fb1", "fb2"]     # nothing decoded yet
    live.refresh()
    assert {r: s.ready for r, s in live.status.items()} == {"fb0": True, "fb1": False, "fb2": False}
    assert "ready 1/3 live" in progress_line(live, argparse.Namespace(duration=60.0, robots=3), now=1.0)
