"""Every constant of the controller, grouped per behaviour family: :class:`Params` is one flat dataclass (the ROS
parameter names of the agent node) made of each family's own group. Paper values where it gives them; see
docs/controller.md for the rest. Pure."""
from __future__ import annotations

from dataclasses import dataclass, fields

from swarm_core import attacks

from .approach import ApproachParams
from .dispersion import DISPERSIONS, DispersionParams, StepParams
from .motion import MotionParams
from .peers import PeerParams
from .perception import P, PerceptionParams
from .planned import SlotParams
from .ready import ReadyParams
from .refine import RefineParams
from .transport import TransportParams
from .wall_follow import WallFollowParams


@dataclass
class AttackParams:
    # a malicious agent (issue #16): the attack is a property of its controller (swarm_core.attacks)
    attack: str = P(attacks.HONEST, "'' (honest) | lie (announces ready and contact, and DONE, whatever is true) | "
                                    "push (once in contact, drives into the payload at full speed) | drag (once in "
                                    "contact, drives along it at full speed)")


# (a dataclass's fields come from its bases in reverse order: the parameters are listed from ReadyParams on)
LANES = ("outline", "circle")    # SlotParams.lane


@dataclass
class Params(TransportParams, AttackParams, SlotParams, RefineParams, PeerParams, StepParams, WallFollowParams, MotionParams,
             PerceptionParams, ApproachParams, DispersionParams, ReadyParams):
    """Every constant of the controller (one group per behaviour family)."""

    @classmethod
    def from_dict(cls, d: dict) -> Params:
        names = {f.name for f in fields(cls)}
        unknown = set(d) - names
        if unknown:
            raise ValueError(f"unknown controller parameter(s): {', '.join(sorted(unknown))}")
        out = cls(**d)
        if out.attack != attacks.HONEST and out.attack not in attacks.ATTACKS:
            raise ValueError(f"unknown attack {out.attack!r}; choose one of "
                             f"{', '.join((repr(attacks.HONEST), *attacks.NAMES))}")
        if out.lane not in LANES:
            raise ValueError(f"unknown lane {out.lane!r}; choose one of {', '.join(LANES)}")
        if out.dispersion not in DISPERSIONS:
            raise ValueError(f"unknown dispersion {out.dispersion!r}; choose one of {', '.join(DISPERSIONS)}")
        return out

    @classmethod
    def descriptions(cls) -> dict:
        return {f.name: f.metadata.get("description", "") for f in fields(cls)}
