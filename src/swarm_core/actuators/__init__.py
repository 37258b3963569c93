"""Foot-bot actuators as units, like :mod:`swarm_core.sensors`: one module each with the message the controller
sends and the simulator reads. Every unit module defines ``NAME`` (the topic under the robot's namespace),
``MSG_TYPE``, ``encode(stamp, robot, value) -> bytes`` / ``decode(data) -> (stamp, value)`` (serialized CDR,
``raw_io``) and ``to_message`` / ``from_message`` (rclpy message objects). Pure: no rclpy.

Two paths reach the simulator: the agents' (:mod:`.actuation`: the wheels and the emitter in one message per tick,
what the lockstep barrier waits for) and a foreign controller's (:mod:`.wheels`: geometry_msgs/TwistStamped on
``cmd_vel``, with :mod:`.rab_emitter` for one that also broadcasts), for teleop or a navigation stack in realtime
mode and for the robots configured as ``external``.
"""
from __future__ import annotations

from . import actuation, rab_emitter, wheels

UNITS = (actuation,)                # what an agent publishes
FOREIGN_UNITS = (wheels, rab_emitter)  # what a foreign controller may publish instead
