"""ROS parameter names of the graph's nodes (pure: no rclpy): the check every node and the launcher make of the
parameter names they are given.

Each package keeps its node's table ({name: (default, description)}) in its own ``parameters`` module and registers
it under the entry-point group ``swarm.node_parameters`` (pyproject.toml), so that this layer finds every node's
table without importing the packages above it. An unknown name is an error that names the node and the closest
valid name. A name that belongs to another node of the graph is accepted everywhere, so a shared ``/**`` section
works as it does in ROS 2 launch files.
"""
from __future__ import annotations

import difflib
from dataclasses import field
from functools import lru_cache
from importlib.metadata import entry_points

GROUP = "swarm.node_parameters"
# parameters every rclpy node has, and the prefixes of standard ones
BUILTIN = {"use_sim_time", "start_type_description_service"}
BUILTIN_PREFIXES = ("qos_overrides.",)


def P(default, description: str):
    """A dataclass field with its description: a parameter of a pure core that a node declares as a ROS parameter,
    the description its descriptor (the controller's Params, the world's WorldConfig)."""
    return field(default=default, metadata={"description": description})


class ParameterNameError(ValueError):
    pass


@lru_cache(maxsize=1)
def tables() -> dict:
    """{node name: {parameter: (default, description)}} of every node of the graph (the registered tables)."""
    found = {ep.name: ep.load()() for ep in entry_points(group=GROUP)}
    if not found:
        raise ParameterNameError(f"no node parameter tables are registered (entry points {GROUP!r}): the project "
                                 "is not installed; run 'make install'")
    return found


def known(name: str, names) -> bool:
    return name in names or name in BUILTIN or name.startswith(BUILTIN_PREFIXES)


def unknown_error(node: str, name: str, names) -> str:
    close = difflib.get_close_matches(name, sorted(names), n=1, cutoff=0.5)
    hint = f"; did you mean '{close[0]}'?" if close else ""
    return f"unknown parameter '{name}' for node {node}{hint}"


def check_overrides(node: str, own, overrides) -> None:
    """A node's check of its parameter overrides: each must be its own, a builtin, or another node's of the graph
    (from a shared section). Raises :class:`ParameterNameError` for the first that is none."""
    everyone = set().union(*(t.keys() for t in tables().values()))
    for name in overrides:
        if not (known(name, own) or name in everyone):
            raise ParameterNameError(unknown_error(node, name, own))
