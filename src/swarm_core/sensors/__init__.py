"""Foot-bot sensors as units, the ARGoS way: one module per sensor holding both its simulated side and its control
interface, so that a new sensor is one module plus one line in :data:`UNITS`. Pure (numpy, shapely): no rclpy.

Every unit module defines:

``NAME``
    the topic under the robot's namespace (``/<robot>/<NAME>``)
``FIELD``
    the field of :class:`swarm_agent.controller.Sensors` that the agent fills with it (that class is made from
    :data:`UNITS`)
``OPTIONAL`` (and ``ABSENT``)
    whether an agent may run without it (only the agents whose method needs it subscribe), and then the value its
    controller gets instead
``MSG_TYPE``
    its ROS message type, ``pkg/msg/Type``
``SETTINGS``
    ``{setting: (default, description)}``: the simulator's parameters of this sensor (fields of
    :class:`swarm_sim.world.WorldConfig` and ROS parameters of the simulator node)
``enabled(cfg) -> bool``
    whether the simulator runs it with this configuration
``simulate(scene, cfg, rng) -> list``
    every robot's reading of this tick (row i = robot i), from a :class:`Scene`
``value(reading)``
    what the controller gets from a reading without the wire (the closed loop without ROS)
``encode(stamp, robot, reading) -> bytes`` / ``decode(data) -> (stamp, value)``
    the serialized CDR wire format (:mod:`swarm_core.cdr`), used with ``raw_io``
``encode_many(stamp, robots, readings) -> list`` (optional)
    every robot's message of one tick at once (None where the reading is None), byte for byte ``encode``'s
``to_message(stamp, robot, reading)`` / ``from_message(msg) -> (stamp, value)``
    the same with rclpy message objects

Stamps are ``(sec, nanosec)`` pairs. Units run in the order of :data:`UNITS`, which is also the order in which
they draw noise from the world's random generator (same seed, same readings).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import positioning, proximity, range_and_bearing


class Scene(NamedTuple):
    """The world as the sensors see it in one tick (world frame)."""
    names: list              # robot names
    poses: np.ndarray        # n x 3 (x, y, yaw)
    outline: np.ndarray      # payload vertices, k x 2
    polygon: object          # payload as a shapely polygon
    com: np.ndarray          # the CoM beacon's position
    rim: np.ndarray          # each robot's rim-to-payload distance [m]
    alive: np.ndarray        # n bool: robots whose emitters work
    rab_data: list           # the bytes each robot broadcasts
    goal: object = None      # the transport goal beacon's (x, y), None without a goal


UNITS = (proximity, range_and_bearing, positioning)
BY_NAME = {u.NAME: u for u in UNITS}


def optional(unit) -> bool:
    return getattr(unit, "OPTIONAL", False)


def settings() -> dict:
    """Every unit's settings: {name: (default, description)}."""
    return {k: v for u in UNITS for k, v in u.SETTINGS.items()}
