"""The lockstep bundle transport (issue #26): its codec against rclpy's own, its contract, and a run over DDS that
records the same per-robot bytes and the same /swarm/state as the per-robot transport."""
import subprocess
import sys

import pytest

from helpers import Listener, env_for, fresh_domain, stop, wait_until
from swarm_core import bundles, cdr


def test_a_bundle_decodes_with_rclpy_and_back():
    from rclpy.serialization import deserialize_message
    from swarm_msgs.msg import Bundle
    packets = [b"\x00\x01\x00\x00abc", b"", b"\x00\x01\x00\x00" + bytes(range(37))]
    raw = bundles.encode_bundle((12, 300), "g1", ["/fb0/proximity", "/fb0/rab", "/fb9/odom"],
                                ["sensor_msgs/msg/LaserScan", "swarm_msgs/msg/RangeAndBearing", "nav_msgs/msg/Odometry"],
                                packets)
    m = deserialize_message(raw, Bundle)
    assert (m.header.stamp.sec, m.header.stamp.nanosec, m.header.frame_id) == (12, 300, "g1")
    assert list(m.topics) == ["/fb0/proximity", "/fb0/rab", "/fb9/odom"] and m.types[2] == "nav_msgs/msg/Odometry"
    assert bytes(m.data) == b"".join(packets) and list(m.ends) == [7, 7, 48]
    assert bundles.decode_bundle(raw) == ((12, 300), "g1", [(t, ty, p) for t, ty, p in
                                                            zip(m.topics, m.types, packets)])
    with pytest.raises(cdr.CdrError, match="Bundle"):
        bundles.decode_bundle(raw[:-5])


def test_the_groups_parameter_names_its_problems():
    assert bundles.parse_groups(["g0=fb0,fb1", "", "g1=fb2"], ["fb0", "fb1", "fb2"]) == {"g0": ["fb0", "fb1"],
                                                                                         "g1": ["fb2"]}
    for bad, why in ((["g0"], "GROUP=ROBOT"), (["g0=fb7"], "'fb7'"), (["g0=fb0", "g1=fb0"], "two groups")):
        with pytest.raises(ValueError, match=why):
            bundles.parse_groups(bad, ["fb0", "fb1"])


def _channels(path):
    """{topic: [message bytes in order]} and {topic: (schema name, offered QoS)} read back by the mcap library."""
    from mcap.reader import make_reader
    data, meta = {}, {}
    with open(path, "rb") as f:
        r = make_reader(f)
        summary = r.get_summary()
        for c in summary.channels.values():
            meta[c.topic] = (summary.schemas[c.schema_id].name, c.metadata.get("offered_qos_profiles"))
        for _, ch, m in r.iter_messages():
            data.setdefault(ch.topic, []).append(m.data)
    return data, meta


@pytest.mark.slow
def test_bundles_record_the_per_robot_bytes_and_the_same_run(tmp_path, ros_context):
    """The same run with --transport bundle and topics (two agent processes of two robots): every robot's channel
    (proximity, rab, actuation) holds the same bytes in the same order with the same schema and QoS, /swarm/state is
    the same byte for byte, and no bundle topic is in the bag, a viewer of one robot's scan on the domain or not.
    (That the viewer gets the scan is the next test: 8 simulated seconds last about a wall second, which a loaded
    machine's discovery can outlast.)"""
    from sensor_msgs.msg import LaserScan
    runs = {}
    for transport in ("topics", "bundle"):
        domain = fresh_domain()
        bag = tmp_path / f"{transport}.mcap"
        viewer = Listener(domain, LaserScan, "/fb1/proximity", name="viewer") if transport == "bundle" else None
        try:
            r = subprocess.run([sys.executable, "-m", "swarm_bringup.launch", "--domain-id", domain, "--shape",
                                "circle", "-n", "4", "--agents-per-process", "2", "--duration", "8", "--transport",
                                transport, "--record", str(bag), "--quiet"], env=env_for(domain),
                               capture_output=True, text=True, timeout=300)
        finally:
            if viewer is not None:
                viewer.close()
        assert r.returncode in (0, 1), r.stdout + r.stderr
        runs[transport] = _channels(bag)       # (a viewer on the domain changes nothing in the bag, matched or not)
    (a, ma), (b, mb) = runs["topics"], runs["bundle"]
    robots = [t for t in a if t.split("/")[-1] in ("proximity", "rab", "actuation")]
    assert len(robots) == 12 and not [t for t in b if t.startswith("/swarm/bundle")]
    for t in robots + ["/swarm/state"]:
        assert len(a[t]) == 81 and a[t] == b[t], t
        assert ma[t] == mb[t], t


@pytest.mark.slow
def test_a_viewer_of_one_robots_scan_gets_it_from_a_bundled_run():
    """A plain subscriber of /fb1/proximity (standard LaserScan) while the agents' traffic goes in bundles: the
    simulator publishes that robot's own topic as soon as it has a reader."""
    from sensor_msgs.msg import LaserScan
    domain = fresh_domain()
    viewer = Listener(domain, LaserScan, "/fb1/proximity", name="viewer")
    run = subprocess.Popen([sys.executable, "-m", "swarm_bringup.launch", "--domain-id", domain, "--shape", "circle",
                            "-n", "4", "--agents-per-process", "2", "--duration", "600", "--transport", "bundle",
                            "--no-record", "--quiet"], env=env_for(domain), stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
    try:
        heard = wait_until(lambda: len(viewer.msgs) >= 3, timeout=90.0)
    finally:
        out = stop(run, timeout=30.0)
        viewer.close()
    assert heard, out
    assert viewer.msgs[-1].header.frame_id == "fb1/base_link" and len(viewer.msgs[-1].ranges) == 24


@pytest.mark.slow
def test_the_grouping_of_agents_changes_no_byte_of_a_run(tmp_path, ros_context):
    """Determinism across groupings: the same bundled run with one agent process of four robots, then four of one
    (per-robot topics: a process of one robot has no bundle) records the same per-robot channels and /swarm/state,
    byte for byte, including the range-and-bearing messages the simulator encodes in one pass (lockstep: the
    actuation of tick k is answered before tick k+1; broadcast bytes take effect at the next tick whatever their
    order), over 15 s of the run."""
    runs = {}
    for per in ("4", "1"):
        domain = fresh_domain()
        bag = tmp_path / f"per{per}.mcap"
        r = subprocess.run([sys.executable, "-m", "swarm_bringup.launch", "--domain-id", domain, "--shape", "square",
                            "-n", "4", "--agents-per-process", per, "--duration", "15", "--record", str(bag),
                            "--quiet", "--seed", "3"], env=env_for(domain), capture_output=True, text=True,
                           timeout=300)
        assert r.returncode in (0, 1), r.stdout + r.stderr
        runs[per] = _channels(bag)[0]
    a, b = runs["4"], runs["1"]
    robots = [t for t in a if t.split("/")[-1] in ("proximity", "rab", "actuation")]
    assert len(robots) == 12
    for t in robots + ["/swarm/state"]:
        assert len(a[t]) == 151 and a[t] == b[t], t


@pytest.mark.slow
def test_a_node_on_fast_dds_defaults_hears_a_big_swarm_on_the_shared_memory_profile():
    """Past ~104 robots the run's nodes use the launcher's Fast DDS profile (a big shared-memory segment, loopback
    UDP, swarm_bringup.dds); a user's node on rmw_fastrtps' defaults (localhost discovery, no profile) still finds
    the run and hears a robot's scan and /swarm/state."""
    from sensor_msgs.msg import LaserScan
    from swarm_msgs.msg import SwarmState
    domain = fresh_domain()
    scan = Listener(domain, LaserScan, "/fb1/proximity", name="viewer")
    state = Listener(domain, SwarmState, "/swarm/state", name="monitor")
    run = subprocess.Popen([sys.executable, "-m", "swarm_bringup.launch", "--domain-id", domain, "-n", "120",
                            "--duration", "600", "--no-record", "--quiet", "--startup-timeout", "300"],
                           env=env_for(domain), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        heard = wait_until(lambda: len(scan.msgs) >= 2 and len(state.msgs) >= 2, timeout=240.0)
    finally:
        out = stop(run, timeout=60.0)
        scan.close()
        state.close()
    assert heard, out
    assert "a 4 MB shared-memory segment" in out and len(state.msgs[-1].robots) == 120
