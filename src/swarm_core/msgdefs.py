"""ros2msg schema text for MCAP (the rosbag2 convention), built from the installed .msg/.srv files (pure).

A schema is the type's own definition, then for every nested type, depth first and each once: a newline, a line of
80 '=', ``MSG: pkg/Type`` and that type's definition. Service event types (``pkg/srv/Name_Event``, ROS 2 service
introspection) are described the way rosbag2 describes them: info, request and response sequences. The nested
types come from rosidl's own parser (:mod:`swarm_core.interfaces`); the text stored is the files' own.
"""
from __future__ import annotations

from swarm_core.interfaces import InterfaceError, definition_text, message, service

SEPARATOR = "=" * 80


class SchemaError(LookupError):
    pass


def _spec(full: str):
    """(definition text, parsed specification) of 'pkg/Type', 'pkg/Srv_Request' or 'pkg/Srv_Response'."""
    pkg, name = full.split("/")
    if name.endswith(("_Request", "_Response")):
        srv, part = name.rsplit("_", 1)
        spec = service(pkg, srv)
        req, _, res = definition_text(pkg, "srv", srv).partition("\n---")
        text = req.strip("\n") + "\n" if part == "Request" else res.lstrip("-\n").strip("\n") + "\n"
        return text, spec.request if part == "Request" else spec.response
    return definition_text(pkg, "msg", name), message(pkg, name)


def _nested(spec) -> list[str]:
    """The non-primitive field types of a specification, as 'pkg/Type', in order."""
    return [f"{f.type.pkg_name}/{f.type.type}" for f in spec.fields if not f.type.is_primitive_type()]


def message_definition(type_name: str) -> str:
    """Schema text for 'pkg/msg/Type' (or 'pkg/srv/Name_Event')."""
    pkg, kind, name = type_name.split("/")
    try:
        if kind == "srv" and name.endswith("_Event"):
            srv = name[: -len("_Event")]
            top = f"service_msgs/ServiceEventInfo info\n{srv}_Request[<=1] request\n{srv}_Response[<=1] response\n"
            roots = ["service_msgs/ServiceEventInfo", f"{pkg}/{srv}_Request", f"{pkg}/{srv}_Response"]
        elif kind == "msg":
            top, spec = _spec(f"{pkg}/{name}")
            roots = _nested(spec)
        else:
            raise SchemaError(f"cannot describe {type_name}")
        seen: dict[str, str] = {}

        def walk(types):
            for t in types:
                if t not in seen:
                    text, spec = _spec(t)
                    seen[t] = text
                    walk(_nested(spec))

        walk(roots)
    except InterfaceError as exc:
        raise SchemaError(str(exc)) from None
    parts = [top.rstrip("\n")] + [f"{SEPARATOR}\nMSG: {t}\n{text.rstrip(chr(10))}" for t, text in seen.items()]
    return "\n".join(parts) + "\n"
