"""Test isolation for everything that touches DDS: localhost-only discovery and a ROS_DOMAIN_ID of this run's own.

Set here, at import time, so every test and every child process it starts inherits them; the caller sets nothing.
"""
import os
import sys
from pathlib import Path

import pytest

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.pop("ROS_LOCALHOST_ONLY", None)
# A domain id from this process id: parallel runs on one machine get different ids (0-101 are valid);
# tests that start a graph of their own take further ids from helpers.fresh_domain().
os.environ["ROS_DOMAIN_ID"] = str(os.getpid() % 90)
os.environ.setdefault("AMENT_PREFIX_PATH", sys.prefix)
os.environ["PYTHONUNBUFFERED"] = "1"

sys.path.insert(0, str(Path(__file__).parent))


@pytest.fixture(scope="session")
def ros_context():
    """One rclpy context for the in-process parts of the tests."""
    import rclpy
    rclpy.init()
    yield
    rclpy.try_shutdown()
