"""The methods a swarm can run (``--method``), in one registry used by the agent node, the launcher and the
experiments. Pure: no rclpy.

A method is the behaviour families its controller is made of (:mod:`swarm_agent.controller`; each family one
module, handling its states), the :class:`~swarm_agent.controller.Params` it changes from their defaults, and what
the rest of the graph must provide: a plan (grasp slots from ``/plan_grasp``, one ``goal`` per robot) and the
positioning sensor (``/<robot>/odom``). Adding a method is one entry here (plus, for a new behaviour, one module
with its family, listed in the entry's ``families``).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .controller import DISPERSIONS, FAMILIES, Controller, Params


@dataclass(frozen=True)
class Method:
    name: str
    summary: str
    params: dict = field(default_factory=dict)     # Params overrides (the defaults of this method's agents)
    needs_plan: bool = False                       # the launcher asks /plan_grasp and gives each agent a goal
    needs_odometry: bool = False                   # the simulator publishes /<robot>/odom for it
    families: tuple = FAMILIES                      # its controller's behaviour families (a later one's handlers win)

    def controller(self, name: str, params: Params) -> Controller:
        """The controller of robot ``name`` running this method with ``params`` (:meth:`params_with`)."""
        return Controller(name, params, self.families)

    def params_with(self, values: dict | None = None) -> Params:
        """This method's Params: the chosen dispersion's defaults, the method's overrides, then ``values`` (explicit
        settings win)."""
        values = values or {}
        dispersion = values.get("dispersion", self.params.get("dispersion", Params.dispersion))
        reading = DISPERSIONS.get(dispersion)
        return Params.from_dict({**(reading.params if reading else {}), **self.params, **values})


# the refinement of both methods that refine (potential-refine after its dispersion, hybrid after its slots): a
# crowd makes room for the robots out of contact and shifts as a row, at twice the base speed (issue #24; on
# hybrid since the generated cases showed a robot left outside a full corner, docs/controller.md)
REFINEMENT = {"refine_room": 0.1, "refine_push": True, "refine_max_speed": 0.06}

METHODS: dict[str, Method] = {m.name: m for m in (
    Method("potential", "the paper's artificial-potential controller (Eq. 1 dispersion, Eq. 2 wall following, "
                        "N loops)"),
    # one dispersion, then the refinement: the paper's wall-follow loops would leave it no time in 60 s; a short
    # READY wait, a detour round the crowd and a refinement that makes room are what large swarms need (issue #24)
    Method("potential-refine", "one dispersion, then this project's on-board refinement of the support centroid",
           params={"refine": True, "loops": 0, "ghosts": True, "relay": True, "detour": True, **REFINEMENT,
                   "ready_timeout": 10.0}, needs_odometry=True),
    Method("oddrugs", "grasp slots planned by OddRuGS (/plan_grasp), one assigned to each robot, reached with the "
                      "positioning sensor", params={"replan": True}, needs_plan=True, needs_odometry=True),
    Method("hybrid", "the paper's proposed combination: the planned slots as the start, then the on-board refinement",
           params={"hold_then_refine": True, "ghosts": True, "replan": True, "relay": True, **REFINEMENT},
           needs_plan=True, needs_odometry=True),
)}
NAMES = tuple(METHODS)


def get(name: str) -> Method:
    try:
        return METHODS[name]
    except KeyError:
        raise ValueError(f"unknown method {name!r}; choose one of {', '.join(NAMES)}") from None
