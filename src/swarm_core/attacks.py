"""The malicious agents (``--malicious ROBOT:ATTACK``, issue #16): one registry that the agents' controller, the
simulator, the launcher and the offline runner all read. Pure.

An attack is a property of the malicious robot's controller (``attack`` parameter); the simulator only needs to
know which robots are malicious (never live) and which do not carry (never counted as supports).
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Attack:
    name: str
    summary: str
    carries: bool              # its contact counts as a support (a liar touches and carries; a pusher does not)
    lies: bool = False         # broadcasts ready, contact and DONE, whatever is true
    drive: str = ""            # once in contact, at full speed: "into" the payload, or "along" it (ccw)


ATTACKS: dict[str, Attack] = {a.name: a for a in (
    Attack("lie", "announces ready, contact and DONE, whatever is true", carries=True, lies=True),
    Attack("push", "once in contact, drives into the payload at full speed", carries=False, drive="into"),
    Attack("drag", "once in contact, drives along it at full speed", carries=False, drive="along"),
)}
NAMES = tuple(ATTACKS)
HONEST = ""                    # the ``attack`` parameter of an honest agent


def get(name: str) -> Attack:
    try:
        return ATTACKS[name]
    except KeyError:
        raise ValueError(f"unknown attack {name!r}; choose one of {', '.join(NAMES)}") from None


def parse(spec: str, names) -> tuple[str, Attack]:
    """``ROBOT:ATTACK`` -> (robot, attack), the robot one of ``names``; ValueError naming what is wrong."""
    robot, _, attack = spec.partition(":")
    if robot not in names:
        raise ValueError(f"{spec}: no robot {robot!r} in this run ({names[0]}..{names[-1]})")
    if attack not in ATTACKS:
        raise ValueError(f"{spec}: unknown attack {attack!r}; choose one of {', '.join(NAMES)}")
    return robot, ATTACKS[attack]
