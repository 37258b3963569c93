"""The base of a behaviour family: the states it handles and the state it keeps. Pure.

A family is one class in one module: ``NAME`` (the controller reaches it as ``controller.<NAME>``), ``HANDLERS``
(state -> the name of its method that handles that state: it gets the tick's
:class:`~swarm_agent.controller.perception.Percept` and returns the wheel speeds), and its own parameters as a
dataclass that :class:`~swarm_agent.controller.params.Params` includes. A method (:mod:`swarm_agent.methods`) lists
the families its controller is built from; a later family's handlers replace an earlier one's.
"""
from __future__ import annotations


class Behaviour:
    NAME = ""
    HANDLERS: dict = {}

    def __init__(self, controller):
        self.c = controller          # the state machine: its parameters (c.p), state, motion (c.motion), peers

    def entered(self, state, t: float) -> None:
        """Called on every state change (and on the first tick), after the controller's own bookkeeping."""
