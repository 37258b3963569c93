"""swarm_core.cdr: the hand-written wire format of the lockstep messages is what rclpy sends and reads.

Fast CDR leaves alignment padding uninitialised, so bytes are compared by length and through rclpy's own
deserializer, and our decoder is run on rclpy's bytes."""
import math

import numpy as np
import pytest
from geometry_msgs.msg import TwistStamped
from nav_msgs.msg import Odometry
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import LaserScan
from swarm_msgs.msg import Actuation, AgentStatus, RabData, RabReading, RangeAndBearing

from swarm_core import cdr

FRAMES = ["", "a", "fb0/base_link", "fb10/base_link", "robot_with_a_long_name/base_link", "ab", "abc", "abcd"]
STAMP = (123, 456789)


def same_wire(ours: bytes, msg):
    """Our bytes are rclpy's bytes up to padding: the same length (rclpy's padded to 4 bytes, as Fast DDS carries
    every payload), and rclpy reads both back as the same message (``msg`` itself up to float32 rounding)."""
    theirs = serialize_message(msg)
    assert len(ours) in (len(theirs), len(theirs) + (-len(theirs)) % 4)
    assert deserialize_message(ours, type(msg)) == deserialize_message(theirs, type(msg))
    return theirs


def header(m, frame):
    m.header.stamp.sec, m.header.stamp.nanosec = STAMP
    m.header.frame_id = frame
    return m


@pytest.mark.parametrize("frame", FRAMES)
def test_laser_scan_matches_rclpy(frame):
    rng = np.random.default_rng(len(frame))
    ranges = np.where(rng.random(24) < 0.5, np.inf, rng.random(24) * 0.1)
    intensities = rng.random(24)
    m = header(LaserScan(), frame)
    m.angle_min, m.angle_max, m.angle_increment = math.pi / 24, math.pi * 47 / 24, math.pi / 12
    m.scan_time, m.range_min, m.range_max = 0.1, 0.0, 0.1
    m.ranges, m.intensities = ranges.tolist(), intensities.tolist()
    ours = cdr.encode_laser_scan(STAMP, frame, m.angle_min, m.angle_max, m.angle_increment, 0.0, 0.1, 0.0, 0.1,
                                 ranges, intensities)
    theirs = same_wire(ours, m)
    for data in (ours, theirs):
        stamp, f, r, i = cdr.decode_laser_scan(data)
        assert stamp == STAMP and f == frame
        assert np.array_equal(r, np.float32(ranges)) and np.array_equal(i, np.float32(intensities))


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("n", [0, 1, 3, 11])
def test_range_and_bearing_matches_rclpy(frame, n):
    readings = [(f"fb{k}" if k % 4 else "payload", 0.1 * k + 0.01, -3.0 + 0.5 * k,
                 bytes(range(k % 5))) for k in range(n)]
    m = header(RangeAndBearing(), frame)
    m.readings = [RabReading(sender=s, range=r, bearing=b, data=d) for s, r, b, d in readings]
    ours = cdr.encode_range_and_bearing(STAMP, frame, readings)
    theirs = same_wire(ours, m)
    assert cdr.decode_range_and_bearing(ours) == cdr.decode_range_and_bearing(theirs) == (STAMP, frame, readings)


def runs_of_readings(seed: int) -> list:
    """Readings as a big swarm's are sent: runs of one shape (senders of one length, data of one length: fb10-fb99
    broadcasting 4 bytes) between single readings of other shapes, in random lengths."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < 150:
        width, dlen, run = int(rng.integers(1, 9)), int(rng.choice([0, 1, 3, 4, 4, 7, 8, 12])), int(rng.integers(1, 40))
        for _ in range(run):
            name = "".join(rng.choice(list("abfz0123456789é"), width))
            data = rng.integers(0, 256, dlen, dtype=np.uint8).tobytes()
            out.append((name, float(rng.uniform(0, 3)), float(rng.uniform(-math.pi, math.pi)), data))
    return out


@pytest.mark.parametrize("seed", range(12))
def test_range_and_bearing_runs_read_at_once_are_what_rclpy_reads(seed):
    """The decoder reads runs of same-shape readings as numpy arrays (cdr.RUN_MIN or more): against rclpy's own
    deserializer on generated messages of runs and single readings, names of 1-8 characters (some not ASCII), data
    of 0-12 bytes."""
    readings = runs_of_readings(seed)
    frame = FRAMES[seed % len(FRAMES)]
    ours = cdr.encode_range_and_bearing(STAMP, frame, readings)
    m = deserialize_message(ours, RangeAndBearing)
    assert [(x.sender, x.range, x.bearing, bytes(x.data)) for x in m.readings] == readings
    assert cdr.decode_range_and_bearing(ours) == cdr.decode_range_and_bearing(serialize_message(m)) == \
        (STAMP, frame, readings)


def test_a_range_and_bearing_cut_inside_a_run_is_a_clear_error():
    readings = [(f"fb{k}", 1.0, 0.5, b"S\x03\x01\x03") for k in range(10, 60)]
    whole = cdr.encode_range_and_bearing(STAMP, "fb0/base_link", readings)
    for cut in (len(whole) - 3, len(whole) // 2, 60):
        with pytest.raises(cdr.CdrError):
            cdr.decode_range_and_bearing(whole[:cut])


@pytest.mark.parametrize("frame", FRAMES)
def test_twist_stamped_matches_rclpy(frame):
    m = header(TwistStamped(), frame)
    m.twist.linear.x, m.twist.linear.y, m.twist.angular.z = 0.25, -1e-9, -1.5
    ours = cdr.encode_twist_stamped(STAMP, frame, (0.25, -1e-9, 0.0), (0.0, 0.0, -1.5))
    theirs = same_wire(ours, m)
    assert cdr.decode_twist_stamped(ours) == cdr.decode_twist_stamped(theirs) == \
        (STAMP, frame, (0.25, -1e-9, 0.0), (0.0, 0.0, -1.5))


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("data", [b"", b"S", b"S\x03\x01\x03", b"abcde", bytes(range(64))])
@pytest.mark.parametrize("gripper", [False, True])
def test_actuation_matches_rclpy(frame, data, gripper):
    """The agents' one message per tick: header, twist (8-byte aligned after a header of any length), bytes,
    gripper."""
    m = header(Actuation(), frame)
    m.twist.linear.x, m.twist.angular.z = 0.0987654321, -0.75
    m.rab_data = data
    m.gripper = gripper
    ours = cdr.encode_actuation(STAMP, frame, (0.0987654321, 0.0, 0.0), (0.0, 0.0, -0.75), data, gripper)
    theirs = same_wire(ours, m)
    assert cdr.decode_actuation(ours) == cdr.decode_actuation(theirs) == \
        (STAMP, frame, (0.0987654321, 0.0, 0.0), (0.0, 0.0, -0.75), data, gripper)


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("robot, name, ready, contact, estimate", [
    ("fb0", "DISPERSE", False, False, math.nan), ("fb12", "GOTO_SLOT", True, False, 0.0123456789),
    ("a_long_robot", "AT", False, True, -1.5)])
def test_agent_status_matches_rclpy(frame, robot, name, ready, contact, estimate):
    """The heartbeat on /swarm/status: strings of every length mod 4 around a byte, two bools, a uint32 and a
    float64 (8-aligned after them)."""
    m = header(AgentStatus(), frame)
    m.robot, m.state, m.state_name, m.ready, m.cycle, m.contact = robot, 3, name, ready, 70001, contact
    m.com_error_estimate = estimate
    ours = cdr.encode_agent_status(STAMP, frame, robot, 3, name, ready, 70001, contact, estimate)
    theirs = serialize_message(m)
    assert len(ours) in (len(theirs), len(theirs) + (-len(theirs)) % 4)
    got = deserialize_message(ours, AgentStatus)
    assert (got.header.frame_id, got.robot, got.state, got.state_name, got.ready, got.cycle, got.contact) == \
        (frame, robot, 3, name, ready, 70001, contact)
    assert got.com_error_estimate == estimate or (math.isnan(estimate) and math.isnan(got.com_error_estimate))


def test_an_actuation_recorded_before_the_gripper_reads_as_open():
    """Bags of earlier runs hold Actuation without the gripper byte: it decodes, gripper False."""
    w = cdr._twist_stamped(STAMP, "fb0/base_link", (0.1, 0.0, 0.0), (0.0, 0.0, 0.2))
    w.octets(b"S\x01")                           # the message as it was: no gripper byte, with or without padding
    for old in (bytes(w.b), bytes(w.b) + bytes((-len(w.b)) % 4)):
        assert cdr.decode_actuation(old)[-2:] == (b"S\x01", False)
    assert cdr.decode_actuation(cdr.encode_actuation(STAMP, "fb0/base_link", data=b"S\x01", gripper=True))[-1]


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("data", [b"", b"S", b"S\x03\x01\x03", bytes(range(64))])
def test_rab_data_matches_rclpy(frame, data):
    m = header(RabData(), frame)
    m.data = data
    ours = cdr.encode_rab_data(STAMP, frame, data)
    theirs = same_wire(ours, m)
    assert cdr.decode_rab_data(ours) == cdr.decode_rab_data(theirs) == (STAMP, frame, data)


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("child", ["", "fb0/base_link", "abc"])
def test_odometry_matches_rclpy(frame, child):
    m = header(Odometry(), frame)
    m.child_frame_id = child
    m.pose.pose.position.x, m.pose.pose.position.y = 1.25, -0.5
    m.pose.pose.orientation.z, m.pose.pose.orientation.w = math.sin(0.3), math.cos(0.3)
    ours = cdr.encode_odometry(STAMP, frame, child, (1.25, -0.5, 0.0), (0.0, 0.0, math.sin(0.3), math.cos(0.3)))
    theirs = same_wire(ours, m)
    assert cdr.decode_odometry(ours) == cdr.decode_odometry(theirs) == \
        (STAMP, frame, child, (1.25, -0.5, 0.0), (0.0, 0.0, math.sin(0.3), math.cos(0.3)), (0.0,) * 3, (0.0,) * 3)


@pytest.mark.parametrize("bad", [b"", b"\x01\x00\x00\x00" + bytes(40), b"\x00\x01\x00\x00\x01"])
def test_garbage_is_a_clear_error(bad):
    for decode in (cdr.decode_laser_scan, cdr.decode_range_and_bearing, cdr.decode_twist_stamped,
                   cdr.decode_rab_data, cdr.decode_actuation, cdr.decode_odometry):
        with pytest.raises(cdr.CdrError):
            decode(bad)


@pytest.mark.parametrize("frames", [FRAMES[:3], FRAMES[3:], FRAMES[::-1], []])
def test_tf_message_matches_rclpy(frames):
    from geometry_msgs.msg import TransformStamped
    from tf2_msgs.msg import TFMessage
    rng = np.random.default_rng(len(frames))
    ours_in, m = [], TFMessage()
    for i, f in enumerate(frames):
        xyz, quat = tuple(rng.normal(size=3)), tuple(rng.normal(size=4))
        ours_in.append(((STAMP[0] + i, STAMP[1]), "world", f, xyz, quat))
        t = TransformStamped()
        t.header.stamp.sec, t.header.stamp.nanosec = STAMP[0] + i, STAMP[1]
        t.header.frame_id, t.child_frame_id = "world", f
        t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = xyz
        r = t.transform.rotation
        r.x, r.y, r.z, r.w = quat
        m.transforms.append(t)
    theirs = same_wire(cdr.encode_tf_message(ours_in), m)
    assert cdr.decode_tf_message(theirs) == [(s, p, c, pytest.approx(x), pytest.approx(q)) for s, p, c, x, q in ours_in]


def test_marker_array_matches_rclpy():
    from geometry_msgs.msg import Point
    from visualization_msgs.msg import Marker, MarkerArray
    rng = np.random.default_rng(5)
    ours, m = [], MarkerArray()
    for i, (ns, text, npts) in enumerate([("", "", 0), ("robots", "fb0", 0), ("payload", "", 5), ("names", "abc", 2),
                                          ("x" * 7, "fb10", 1)]):
        pose, scale, color = tuple(rng.normal(size=7)), tuple(rng.random(3)), tuple(float(np.float32(c))
                                                                                    for c in rng.random(4))
        pts = [tuple(rng.normal(size=3)) for _ in range(npts)]
        ours.append((ns, i, i % 4, i % 3, pose, scale, color, pts, text))
        mk = Marker()
        mk.header.stamp.sec, mk.header.stamp.nanosec = STAMP
        mk.header.frame_id, mk.ns, mk.id, mk.type, mk.action, mk.text = "world", ns, i, i % 4, i % 3, text
        p = mk.pose
        p.position.x, p.position.y, p.position.z = pose[:3]
        p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w = pose[3:]
        mk.scale.x, mk.scale.y, mk.scale.z = scale
        mk.color.r, mk.color.g, mk.color.b, mk.color.a = color
        mk.points = [Point(x=x, y=y, z=z) for x, y, z in pts]
        m.markers.append(mk)
    same_wire(cdr.encode_marker_array(STAMP, "world", ours), m)
    same_wire(cdr.encode_marker_array(STAMP, "world", []), MarkerArray())


def test_header_stamp_is_read_without_decoding_the_rest():
    from swarm_msgs.msg import SwarmState
    m = SwarmState()
    m.header.stamp.sec, m.header.stamp.nanosec, m.header.frame_id = 12, 300_000_000, "world"
    m.robots, m.com_error = ["fb0", "fb1"], 0.25
    assert cdr.header_stamp(serialize_message(m)) == (12, 300_000_000)
    with pytest.raises(cdr.CdrError):
        cdr.header_stamp(b"\x01\x00")


@pytest.mark.parametrize("seed", range(40))
def test_range_and_bearing_in_one_pass_is_the_per_reading_encoding(seed):
    """The simulator's numpy encoder of a tick's readings (range_and_bearing.encode_many) writes, for any names,
    broadcast lengths, drops and beacon, the bytes of the per-reading encoder, robot by robot (None stays None)."""
    from swarm_core.sensors import range_and_bearing as rab
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 40))
    names = [f"fb{i}" + "x" * int(rng.integers(0, 4)) for i in range(n)]
    data = [bytes(rng.integers(0, 255, int(rng.integers(0, 11)), dtype=np.uint8)) for _ in range(n)]
    poses = np.column_stack([rng.uniform(-1, 1, (n, 2)), rng.uniform(-3, 3, n)])
    rows = rab.rows(names, poses, rng.random(n) > 0.2, data, (0.1, 0.2), np.random.default_rng(seed),
                    float(rng.uniform(0.01, 3)), drop=0.2 if seed % 3 == 0 else 0.0,
                    beacon_range=float(rng.uniform(0.01, 2)))
    if seed % 4 == 0:
        rows[0] = None
    robots = [f"r{i}" * int(rng.integers(1, 4)) for i in range(n)]
    expected = [None if r is None else cdr.encode_range_and_bearing(STAMP, f"{robot}/base_link", list(r))
                for robot, r in zip(robots, rows)]
    assert rab.encode_many(STAMP, robots, rows) == expected


@pytest.mark.parametrize("n", [0, 1, 2, 3, 7])
@pytest.mark.parametrize("frame", ["world", "w", "abcd"])
def test_swarm_state_matches_rclpy(n, frame):
    from geometry_msgs.msg import Pose2D
    from swarm_msgs.msg import SwarmState
    rng = np.random.default_rng(n)
    names = [f"fb{i}" * (i % 3 + 1) for i in range(n)]
    poses = rng.normal(size=(n, 3))
    contact, failed = rng.random(n) < 0.5, rng.random(n) < 0.3
    status = rng.integers(0, 5, n)
    shares = rng.random(n)
    pp, com = (0.1, -0.2, 0.3), (0.4, 0.5)
    m = header(SwarmState(), frame)
    m.tick, m.robots = 12345678901, names
    m.poses = [Pose2D(x=float(x), y=float(y), theta=float(a)) for x, y, a in poses]
    m.contact, m.failed, m.status = [bool(c) for c in contact], [bool(f) for f in failed], [int(s) for s in status]
    m.payload_pose = Pose2D(x=pp[0], y=pp[1], theta=pp[2])
    m.com.x, m.com.y = com
    m.com_error, m.viable, m.stability_margin = 0.01, True, float("nan")
    m.load_shares = shares.tolist()
    m.live_com_error, m.live_viable, m.payload_drift = 0.02, False, 0.003
    ours = cdr.encode_swarm_state(STAMP, frame, m.tick, names, poses, contact, failed, status, pp, com, 0.01, True,
                                  float("nan"), shares, 0.02, False, 0.003)
    theirs = serialize_message(m)
    assert len(ours) == len(theirs)
    assert cdr.swarm_state_tick(theirs) == cdr.swarm_state_tick(ours) == 12345678901
    got = deserialize_message(ours, SwarmState)
    assert math.isnan(got.stability_margin)
    got.stability_margin = m.stability_margin = 0.0      # (NaN is not equal to itself)
    assert got == m
