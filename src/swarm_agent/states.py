"""The agent states: one enumeration, whose names and numbers are the constants of ``swarm_msgs/msg/AgentStatus``
(read from the installed .msg file with rosidl's parser, so the message, the controller, the bags and the tools can
never disagree). Pure: no rclpy."""
from __future__ import annotations

from enum import IntEnum

from swarm_core.interfaces import constants

State = IntEnum("State", constants("swarm_msgs", "AgentStatus"), module=__name__)
State.__doc__ = "Controller states; values = swarm_msgs/msg/AgentStatus constants (the paper's Fig. 1 and ours)."
