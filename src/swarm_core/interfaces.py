"""The installed ROS interface definitions (.msg/.srv), found in the ament share folders and parsed with rosidl's
own parser (``rosidl_adapter.parser``), never with regular expressions. Pure: no rclpy, no DDS.

Used for the MCAP schemas (:mod:`swarm_core.msgdefs`) and for the agent states, whose names and numbers are the
constants of ``swarm_msgs/msg/AgentStatus`` (:mod:`swarm_agent.states`).
"""
from __future__ import annotations

import os
import sys
from functools import cache
from pathlib import Path

from rosidl_adapter import parser


class InterfaceError(LookupError):
    """An interface definition that is not installed or cannot be parsed."""


def share_dirs() -> list[Path]:
    """The ``share`` folders of every ament prefix, then this interpreter's own (where the pip wheels install)."""
    dirs = [Path(p) / "share" for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    dirs.append(Path(sys.prefix) / "share")
    return dirs


def definition_file(pkg: str, kind: str, name: str) -> Path:
    """The installed ``<pkg>/<kind>/<name>.<kind>`` file (kind: msg or srv)."""
    for d in share_dirs():
        f = d / pkg / kind / f"{name}.{kind}"
        if f.is_file():
            return f
    raise InterfaceError(f"no definition of {pkg}/{kind}/{name} under {', '.join(map(str, share_dirs()))}")


def definition_text(pkg: str, kind: str, name: str) -> str:
    return definition_file(pkg, kind, name).read_text()


def _parse(parse, pkg: str, kind: str, name: str):
    try:
        return parse(pkg, str(definition_file(pkg, kind, name)))
    except parser.InvalidSpecification as exc:
        raise InterfaceError(f"{pkg}/{kind}/{name}: {exc}") from None


@cache
def message(pkg: str, name: str) -> parser.MessageSpecification:
    """The parsed ``pkg/msg/name``."""
    return _parse(parser.parse_message_file, pkg, "msg", name)


@cache
def service(pkg: str, name: str) -> parser.ServiceSpecification:
    """The parsed ``pkg/srv/name`` (``.request`` and ``.response`` are message specifications)."""
    return _parse(parser.parse_service_file, pkg, "srv", name)


def constants(pkg: str, name: str) -> dict:
    """The constants of ``pkg/msg/name`` in definition order: {name: value}."""
    return {c.name: c.value for c in message(pkg, name).constants}
