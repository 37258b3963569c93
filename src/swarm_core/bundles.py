"""The lockstep bundle transport's contract (pure): which robots travel in which bundle, on which topics.

In lockstep the simulator and each agent process exchange one ``swarm_msgs/Bundle`` per tick each way instead of
one message per robot and topic (issue #26: the per-message cost of DDS dominated a tick). A bundle's packets are
the exact serialized messages of the robots' own topics, so an agent node sees only its robot's readings (its
process demultiplexes), the recorder writes them into the robots' own channels, and the per-robot topics stay the
public interface: the simulator publishes a bundled robot's own topics whenever someone else subscribes to them.
"""
from __future__ import annotations

from .cdr import decode_bundle, encode_bundle

__all__ = ["TRANSPORTS", "answers_topic", "decode_bundle", "encode_bundle", "format_groups", "parse_groups",
           "readings_topic"]

TRANSPORTS = ("bundle", "topics")   # swarm-launch --transport: bundles per agent process, or per-robot topics


def readings_topic(group: str) -> str:
    """Simulator -> agent process ``group``: every one of its robots' readings of a tick."""
    return f"/swarm/bundle/{group}/readings"


def answers_topic(group: str) -> str:
    """Agent process ``group`` -> simulator: every one of its robots' actuation of a tick."""
    return f"/swarm/bundle/{group}/answers"


def format_groups(groups: dict) -> list[str]:
    """{group: [robot, ...]} -> the simulator's ``bundles`` parameter (["g0=fb0,fb1", ...])."""
    return [f"{g}={','.join(robots)}" for g, robots in groups.items()]


def parse_groups(values, names) -> dict:
    """The ``bundles`` parameter -> {group: [robot, ...]}; a robot in no group keeps its own topics. Unknown robots,
    a robot in two groups or a malformed entry raise ValueError naming it."""
    out, seen = {}, set()
    for v in values:
        if not v:
            continue
        group, sep, robots = str(v).partition("=")
        members = [r for r in robots.split(",") if r]
        if not sep or not group or "/" in group or not members:
            raise ValueError(f"bundles: {v!r} is not GROUP=ROBOT,ROBOT,...")
        for r in members:
            if r not in names:
                raise ValueError(f"bundles: {r!r} (group {group}) is not a robot of this run")
            if r in seen:
                raise ValueError(f"bundles: {r!r} is in two groups")
            seen.add(r)
        out[group] = members
    return out
