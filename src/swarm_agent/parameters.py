"""Every ROS parameter of an agent node: {name: (default, description)} (pure: no rclpy): the node's own and one per
field of :class:`~swarm_agent.controller.Params` (the defaults of method ``potential``; a ``method`` sets others)."""
from __future__ import annotations

from dataclasses import fields

from . import methods
from .controller import Params

NODE = {
    "method": ("potential", f"the method this agent runs: {', '.join(methods.NAMES)} (it sets the defaults of the "
                            "controller parameters; each one set explicitly overrides it)"),
    "status_period": (1.0, "sim seconds between heartbeats on /swarm/status"),
    "tick_rate": (10.0, "ticks per simulated second; must match the simulator's"),
    "plan": ("", "planned methods with replan: the launch plan as JSON (payload vertices and CoM, the planner's "
                 "algorithm and seed, every robot's slot), written by the launcher; '' = no re-planning"),
    "raw_io": (True, "sensor and actuator topics as serialized CDR (swarm_core.cdr), skipping rclpy's message "
                     "conversion"),
}


def controller_defaults(values: Params) -> dict:
    """{name: (default as a ROS parameter value, description)} of the controller's parameters."""
    docs = Params.descriptions()
    return {f.name: ([float("nan"), float("nan")] if f.name in FLOAT_ARRAYS and not getattr(values, f.name)
                     else getattr(values, f.name), docs[f.name])
            for f in fields(Params)}


# controller parameters that are arrays of floats, empty by default: a ROS parameter's type comes from its default,
# so these are declared as [nan, nan] and read back as () while they hold a NaN (swarm_agent.node)
FLOAT_ARRAYS = ("goal", "lane_outline")


def table() -> dict:
    return {**NODE, **controller_defaults(Params())}
