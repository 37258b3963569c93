"""The differential drive, commanded on ``/<robot>/cmd_vel`` as geometry_msgs/TwistStamped: value ``(v, w)``
(forward speed [m/s], turn rate [rad/s]); stamped with the tick it answers, frame ``<robot>/base_link``."""
from __future__ import annotations

from swarm_core import cdr

NAME = "cmd_vel"
MSG_TYPE = "geometry_msgs/msg/TwistStamped"


def encode(stamp, robot: str, value) -> bytes:
    v, w = value
    return cdr.encode_twist_stamped(stamp, f"{robot}/base_link", (float(v), 0.0, 0.0), (0.0, 0.0, float(w)))


def decode(data: bytes):
    stamp, _, lin, ang = cdr.decode_twist_stamped(data)
    return stamp, (lin[0], ang[2])


def to_message(stamp, robot: str, value):
    from geometry_msgs.msg import TwistStamped
    v, w = value
    c = TwistStamped()
    c.header.stamp.sec, c.header.stamp.nanosec = stamp
    c.header.frame_id = f"{robot}/base_link"
    c.twist.linear.x = float(v)
    c.twist.angular.z = float(w)
    return c


def from_message(msg):
    return (msg.header.stamp.sec, msg.header.stamp.nanosec), (msg.twist.linear.x, msg.twist.angular.z)
