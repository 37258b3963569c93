"""The positioning sensor (ARGoS ``positioning``), on ``/<robot>/odom`` as nav_msgs/Odometry: the robot's pose in
the ``world`` frame, child frame ``<robot>/base_link``. Only the planned methods use it (``publish_odom``).
The controller gets ``(x, y, yaw)``.
"""
from __future__ import annotations

import math

from swarm_core import cdr

NAME = "odom"
FIELD = "pose"
OPTIONAL = True        # only the agents whose method needs it subscribe (Method.needs_odometry)
ABSENT = None          # what the controller gets without it
MSG_TYPE = "nav_msgs/msg/Odometry"
SETTINGS = {"publish_odom": (False, "run the positioning sensor /<robot>/odom (the planned methods need it)")}


def enabled(cfg) -> bool:
    return bool(cfg.publish_odom)


def simulate(scene, cfg, rng) -> list[tuple]:
    return [(float(x), float(y), float(a)) for x, y, a in scene.poses]


def value(reading: tuple) -> tuple:
    return tuple(reading)


def _yaw(qx, qy, qz, qw) -> float:
    return math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))


# ---- the wire ------------------------------------------------------------------------------------------------------
def encode(stamp, robot: str, pose: tuple) -> bytes:
    x, y, a = pose
    return cdr.encode_odometry(stamp, "world", f"{robot}/base_link", (x, y, 0.0),
                               (0.0, 0.0, math.sin(a / 2), math.cos(a / 2)))


def decode(data: bytes):
    stamp, _, _, (x, y, _), q, _, _ = cdr.decode_odometry(data)
    return stamp, (x, y, _yaw(*q))


def to_message(stamp, robot: str, pose: tuple):
    from nav_msgs.msg import Odometry
    x, y, a = pose
    o = Odometry()
    o.header.stamp.sec, o.header.stamp.nanosec = stamp
    o.header.frame_id, o.child_frame_id = "world", f"{robot}/base_link"
    o.pose.pose.position.x, o.pose.pose.position.y = float(x), float(y)
    o.pose.pose.orientation.z = math.sin(a / 2)
    o.pose.pose.orientation.w = math.cos(a / 2)
    return o


def from_message(msg):
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    return (msg.header.stamp.sec, msg.header.stamp.nanosec), (p.x, p.y, _yaw(q.x, q.y, q.z, q.w))
