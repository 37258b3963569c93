"""The range-and-bearing emitter, on ``/<robot>/rab_data`` as swarm_msgs/RabData: value = the bytes to broadcast
(at most ``footbot.RAB_DATA_SIZE``), stamped with the tick it answers; they reach the others' readings of the next
tick."""
from __future__ import annotations

from swarm_core import cdr

NAME = "rab_data"
MSG_TYPE = "swarm_msgs/msg/RabData"


def encode(stamp, robot: str, value: bytes) -> bytes:
    return cdr.encode_rab_data(stamp, "", value)


def decode(data: bytes):
    stamp, _, payload = cdr.decode_rab_data(data)
    return stamp, payload


def to_message(stamp, robot: str, value: bytes):
    from swarm_msgs.msg import RabData
    d = RabData()
    d.header.stamp.sec, d.header.stamp.nanosec = stamp
    d.data = bytes(value)
    return d


def from_message(msg):
    return (msg.header.stamp.sec, msg.header.stamp.nanosec), bytes(msg.data)
