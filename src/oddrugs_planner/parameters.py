"""Every ROS parameter of the planner node: {name: (default, description)} (pure: no rclpy)."""
from __future__ import annotations

NODE = {
    "threads": (4, "requests solved at once"),
    "introspection": (True, "publish requests and responses on /plan_grasp/_service_event (service introspection)"),
}


def table() -> dict:
    return dict(NODE)
