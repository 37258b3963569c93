"""All of a robot's actuators for one tick in one message, on ``/<robot>/actuation`` as swarm_msgs/Actuation: value
``(v, w, data, gripper)`` (forward speed [m/s], turn rate [rad/s], the bytes the range-and-bearing emitter broadcasts,
at most ``footbot.RAB_DATA_SIZE``, and whether the gripper is shut; ``(v, w, data)`` means open), stamped with the
tick it answers, frame ``<robot>/base_link``. What the agents send; the lockstep barrier waits for one of these per
robot and tick."""
from __future__ import annotations

from swarm_core import cdr

NAME = "actuation"
MSG_TYPE = "swarm_msgs/msg/Actuation"


def encode(stamp, robot: str, value) -> bytes:
    v, w, data, gripper = (*value, False) if len(value) == 3 else value
    return cdr.encode_actuation(stamp, f"{robot}/base_link", (float(v), 0.0, 0.0), (0.0, 0.0, float(w)), data,
                                gripper)


def decode(data: bytes):
    stamp, _, lin, ang, payload, gripper = cdr.decode_actuation(data)
    return stamp, (lin[0], ang[2], payload, gripper)


def to_message(stamp, robot: str, value):
    from swarm_msgs.msg import Actuation
    v, w, data, gripper = (*value, False) if len(value) == 3 else value
    m = Actuation()
    m.header.stamp.sec, m.header.stamp.nanosec = stamp
    m.header.frame_id = f"{robot}/base_link"
    m.twist.linear.x = float(v)
    m.twist.angular.z = float(w)
    m.rab_data = bytes(data)
    m.gripper = bool(gripper)
    return m


def from_message(msg):
    return (msg.header.stamp.sec, msg.header.stamp.nanosec), (msg.twist.linear.x, msg.twist.angular.z,
                                                              bytes(msg.rab_data), bool(msg.gripper))
