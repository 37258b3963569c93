"""Parameter files (pure: no rclpy): what the launcher checks a file against before it starts anything (every node's
registered table, :mod:`swarm_core.parameters`), what the launcher sets for every run, and
how the installed ``config/*.yaml`` files are written."""
from __future__ import annotations

from pathlib import Path

import yaml

from swarm_core.parameters import ParameterNameError, known, tables, unknown_error

__all__ = ["CONFIG_HEADERS", "LAUNCHER_SETS", "ParameterNameError", "config_text", "tables", "validate_file"]

def _flatten(d: dict, prefix="") -> list:
    out = []
    for k, v in d.items():
        if isinstance(v, dict):
            out += _flatten(v, f"{prefix}{k}.")
        else:
            out.append(f"{prefix}{k}")
    return out


def _nodes_of(key: str, ours: dict) -> list:
    """The nodes of ours that a parameter-file section key (``swarm_sim``, ``/**``, ``/fb0/agent``...) applies to."""
    last = key.strip("/").split("/")[-1] if key.strip("/") else "**"
    if last in ("*", "**"):
        return list(ours)
    return [last] if last in ours else []


def validate_file(path, run_values: dict | None = None) -> None:
    """Check a ``ros__parameters`` file: YAML, sections of node names, parameter names known to the nodes they
    apply to, and (with ``run_values``, :func:`swarm_core.run.run_values`) no run-wide setting that contradicts the
    run's. Raises :class:`ParameterNameError` with one line naming the problem."""
    from swarm_core import run
    try:
        data = yaml.safe_load(Path(path).read_text())
    except OSError as exc:
        raise ParameterNameError(f"{path}: cannot read it ({exc.strerror})") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1})" if mark else ""
        raise ParameterNameError(f"{path}: not valid YAML{where}: {getattr(exc, 'problem', exc)}") from None
    if not isinstance(data, dict):
        raise ParameterNameError(f"{path}: expected node names with 'ros__parameters' sections")
    ours = tables()
    for key, section in data.items():
        if not isinstance(section, dict) or not isinstance(section.get("ros__parameters"), dict):
            raise ParameterNameError(f"{path}: section '{key}' has no 'ros__parameters' mapping")
        nodes = _nodes_of(str(key), ours)
        if not nodes:
            continue                                   # a node of someone else's: not ours to judge
        names = set().union(*(ours[n].keys() for n in nodes))
        for name in _flatten(section["ros__parameters"]):
            if not known(name, names):
                raise ParameterNameError(f"{path}: " + unknown_error(
                    nodes[0] if len(nodes) == 1 else f"{key} (any of {', '.join(nodes)})", name, names))
        for node in nodes if run_values is not None else ():
            bad = run.contradictions(node, section["ros__parameters"], run_values)
            if bad:
                raise ParameterNameError(f"{path}: section '{key}': {bad[0]}")


# set by swarm-launch for every run (from its options, the method and the plan): listed, but commented out in the
# installed files, so that `--params agent|sim` never overrides them (every parameter a method or a dispersion
# changes is one: a test checks)
LAUNCHER_SETS = {
    "swarm_sim": {"num_robots", "seed", "duration", "mode", "rate_factor", "executor", "startup_timeout",
                  "initial_poses", "publish_odom", "min_subscribers", "state_subscribers", "wait_for_readers",
                  "wait_for_viewers",
                  "payload_file", "payload_shape", "slots", "faults", "faults_file", "fail_rate", "malicious",
                  "payload_scale", "beacon_range", "external", "tick_rate", "robot_names", "robot_prefix",
                  # --goal / --goal-file: the goal beacon and the transport's ground (swarm_core.transport)
                  "goal_x", "goal_y", "goal_waypoints", "ground_friction", "friction_points"},
    "agent": {"method", "num_robots", "tick_rate", "lane_radius", "lane_outline", "goal", "refine", "loops", "hold_then_refine",
              "dispersion", "b", "attack", "ghosts", "replan", "plan", "relay", "detour", "refine_room",
              "refine_push", "refine_max_speed", "ready_timeout", "make_room_speed"},
}


def config_text(node_key: str, table: dict, header: str, managed=()) -> str:
    """A parameter file listing every parameter of a node with its default and description (how the installed
    ``config/agent.yaml`` and ``config/sim.yaml`` are written; a test checks they match the code). The ``managed``
    ones are listed as comments."""
    import math as _math
    lines = [f"# {line}" for line in header.splitlines()] + [f"{node_key}:", "  ros__parameters:"]
    for name, (default, doc) in table.items():
        if isinstance(default, float) and not _math.isfinite(default):
            value = ".nan"
        elif isinstance(default, (list, tuple)):
            value = "[" + ", ".join(".nan" if isinstance(x, float) and not _math.isfinite(x) else
                                    (f'"{x}"' if isinstance(x, str) else repr(x)) for x in default) + "]"
        else:
            value = yaml.safe_dump(default, default_flow_style=True).strip().removesuffix("...").strip()
        if name in managed:
            lines.append(f"    # {name}: {value}    # set by swarm-launch (its options, the method); {doc}")
        else:
            lines.append(f"    {name}: {value}    # {doc}")
    return "\n".join(lines) + "\n"


CONFIG_HEADERS = {
    "agent": ("agent.yaml", "/**/agent", "Every parameter of the agent nodes (swarm_agent), for all robots at once, with its "
              "default.\nUse: swarm-launch --params agent (this installed file, edited) or --params PATH; see\n"
              "docs/controller.md for why each value. Written by 'make config' (swarm_bringup.parameters); a test keeps "
              "it in sync."),
    "swarm_sim": ("sim.yaml", "swarm_sim", "Every parameter of the simulator node (swarm_sim), with its default; SI units (m, "
                  "rad, s).\nUse: swarm-launch --params sim, or swarm-sim --ros-args --params-file PATH. Written by\n"
                  "'make config' (swarm_bringup.parameters); a test keeps it in sync."),
}


def installed_texts() -> dict:
    """{file name: the text it must hold} of the installed parameter files (``config/agent.yaml``, ``sim.yaml``)."""
    t = tables()
    return {fname: config_text(section, t[key], header, LAUNCHER_SETS.get(key, ()))
            for key, (fname, section, header) in CONFIG_HEADERS.items()}


def main() -> int:
    """``make config``: write the installed parameter files from the parameter tables."""
    from .config import installed
    where = installed()
    for fname, text in installed_texts().items():
        path = where[fname.removesuffix(".yaml")]
        path.write_text(text)
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
