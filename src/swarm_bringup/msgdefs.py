"""ros2msg schema text for MCAP (the rosbag2 convention), built from the installed .msg/.srv files (pure).

A schema is the type's own definition, then for every nested type, depth first and each once: a newline, a line of
80 '=', ``MSG: pkg/Type`` and that type's definition. Service event types (``pkg/srv/Name_Event``, ROS 2 service
introspection) are described the way rosbag2 describes them: info, request and response sequences.
"""
from __future__ import annotations

import os
import re
import sys
from pathlib import Path

PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32",
              "int64", "uint64", "string", "wstring"}
SEPARATOR = "=" * 80


class SchemaError(LookupError):
    pass


def share_dirs() -> list[Path]:
    dirs = [Path(p) / "share" for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    dirs.append(Path(sys.prefix) / "share")
    return dirs


def _find(pkg: str, kind: str, name: str) -> str:
    for d in share_dirs():
        f = d / pkg / kind / f"{name}.{kind}"
        if f.is_file():
            return f.read_text()
    raise SchemaError(f"no definition of {pkg}/{kind}/{name} under {', '.join(map(str, share_dirs()))}")


def _field_types(text: str, pkg: str) -> list[str]:
    """Non-primitive field types of a definition, as 'pkg/Type', in order."""
    out = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip() if not re.match(r"^\s*string\S*\s+\w+\s*=", line) else ""
        if not line:
            continue
        parts = line.split()
        if len(parts) < 2 or "=" in parts[1]:
            continue                       # a constant
        base = re.sub(r"\[.*\]$", "", parts[0])
        base = re.sub(r"<=\d+$", "", base)
        if base in PRIMITIVES:
            continue
        if base == "Header":
            base = "std_msgs/Header"
        elif "/" not in base:
            base = f"{pkg}/{base}"
        p, *_, t = base.split("/")
        out.append(f"{p}/{t}")
    return out


def _msg_text(full: str) -> str:
    pkg, name = full.split("/")
    if name.endswith("_Request") or name.endswith("_Response"):
        srv, part = name.rsplit("_", 1)
        req, res = _find(pkg, "srv", srv).split("\n---", 1)
        return req.strip("\n") + "\n" if part == "Request" else res.lstrip("-\n").strip("\n") + "\n"
    return _find(pkg, "msg", name)


def message_definition(type_name: str) -> str:
    """Schema text for 'pkg/msg/Type' (or 'pkg/srv/Name_Event')."""
    pkg, kind, name = type_name.split("/")
    if kind == "srv" and name.endswith("_Event"):
        srv = name[: -len("_Event")]
        top = (f"service_msgs/ServiceEventInfo info\n{srv}_Request[<=1] request\n{srv}_Response[<=1] response\n")
    elif kind == "msg":
        top = _find(pkg, "msg", name)
    else:
        raise SchemaError(f"cannot describe {type_name}")
    seen: list[str] = []

    def walk(text, p):
        for t in _field_types(text, p):
            if t not in seen:
                seen.append(t)
                walk(_msg_text(t), t.split("/")[0])

    walk(top, pkg)
    parts = [top.rstrip("\n")]
    for t in seen:
        parts.append(f"{SEPARATOR}\nMSG: {t}\n{_msg_text(t).rstrip(chr(10))}")
    return "\n".join(parts) + "\n"
