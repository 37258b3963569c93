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

# `make test-fast` (SWARM_TEST_NO_DDS=1) runs no DDS at all: a test that starts rclpy or a ROS node without the
# `ros` or `slow` marker fails there (rclpy.init refuses; a child process gets a domain id no DDS participant can
# take, helpers.NO_DDS_DOMAIN, so a node it starts fails while --help and argument checks still work)
NO_DDS = os.environ.get("SWARM_TEST_NO_DDS") == "1"
if NO_DDS:
    import rclpy

    def _refuse(*_a, **_k):
        raise RuntimeError("this test uses DDS (rclpy.init) but is not marked 'ros' or 'slow' (make test-fast)")
    rclpy.init = _refuse
    os.environ["ROS_DOMAIN_ID"] = "240"      # = helpers.NO_DDS_DOMAIN, for the children that inherit it


def pytest_collection_modifyitems(config, items):
    """A test that takes the in-process ROS context uses DDS: it is marked ``ros``."""
    for item in items:
        if "ros_context" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.ros)


@pytest.fixture(scope="session")
def ros_context():
    """One rclpy context for the in-process parts of the tests."""
    import rclpy
    rclpy.init()
    yield
    rclpy.try_shutdown()
