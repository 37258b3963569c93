"""The controller of one foot-bot, as a pure state machine (no rclpy); see :mod:`.machine`.

One module per concern: :mod:`.machine` (the state machine), :mod:`.params` (every parameter, one group per
family), :mod:`.perception` (the input and what it says of the payload), :mod:`.peers` (what the robot knows of the
others; with :mod:`.relay`), :mod:`.behaviour` (the base of a family), :mod:`.motion` (turning, driving, sliding),
and one module per behaviour family: :mod:`.approach`,
:mod:`.ready`, :mod:`.dispersion` (Eq. 1, both readings), :mod:`.wall_follow` (Eq. 2), :mod:`.refine`,
:mod:`.planned`. Design choices where the paper is silent are the parameters' defaults, explained in
docs/controller.md.
"""
from swarm_core.sensors.range_and_bearing import BEACON, Reading

from ..states import State
from .dispersion import DISPERSIONS, repulsion
from .machine import FAMILIES, Controller
from .params import Params
from .perception import Percept, Sensors, wrap
from .planned import LANE_CLEARANCE
from .wall_follow import wall_follow_wheels

__all__ = ["BEACON", "DISPERSIONS", "FAMILIES", "LANE_CLEARANCE", "Controller", "Params", "Percept", "Reading",
           "Sensors", "State", "repulsion", "wall_follow_wheels", "wrap"]
