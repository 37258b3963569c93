"""Bag reading without ROS running: a recording cut short (killed recorder) keeps everything but its last chunk."""
from mcap.writer import Writer
from rclpy.serialization import serialize_message

from swarm_bags.bag import summary
from swarm_core.msgdefs import message_definition


def write_bag(path, ticks, chunk_size=4096):
    from swarm_msgs.msg import SwarmState
    with open(path, "wb") as f:
        w = Writer(f, chunk_size=chunk_size)
        w.start(profile="ros2")
        sid = w.register_schema("swarm_msgs/msg/SwarmState", "ros2msg",
                                message_definition("swarm_msgs/msg/SwarmState").encode())
        cid = w.register_channel("/swarm/state", "cdr", sid, {"offered_qos_profiles": ""})
        for k in range(ticks):
            m = SwarmState(tick=k, robots=["fb0", "fb1"], contact=[True, True], failed=[False, False],
                           com_error=1.0 / (k + 1), viable=k > 10, load_shares=[0.5, 0.5])
            m.header.stamp.sec, m.header.stamp.nanosec = divmod(k * 100_000_000, 1_000_000_000)
            w.add_message(cid, log_time=k * 100_000_000, data=serialize_message(m), publish_time=k)
        w.finish()


def test_finished_bag_summary(tmp_path):
    bag = tmp_path / "full.mcap"
    write_bag(bag, 300)
    s = summary(bag)
    assert s["ticks"] == 299 and s["time_to_viable_s"] == 1.1 and s["message_counts"] == {"/swarm/state": 300}


def test_truncated_bag_keeps_all_but_its_last_chunk(tmp_path):
    bag = tmp_path / "full.mcap"
    write_bag(bag, 300)
    cut = tmp_path / "cut.mcap"
    data = bag.read_bytes()
    cut.write_bytes(data[: len(data) * 2 // 3])
    s = summary(cut)
    assert 150 < s["ticks"] < 299                 # most of the run survives, in order
    assert s["message_counts"]["/swarm/state"] == s["ticks"] + 1
