"""Foot-bot actuators as units, like :mod:`swarm_core.sensors`: one module each with the message the agent sends
and the simulator reads. Every unit module defines ``NAME`` (the topic under the robot's namespace), ``MSG_TYPE``,
``encode(stamp, robot, value) -> bytes`` / ``decode(data) -> (stamp, value)`` (serialized CDR, ``raw_io``) and
``to_message`` / ``from_message`` (rclpy message objects). Pure: no rclpy.
"""
from __future__ import annotations

from . import rab_emitter, wheels

UNITS = (wheels, rab_emitter)
