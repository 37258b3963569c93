"""The run contract: what every node of one run must agree on (pure: no rclpy).

The launcher owns these settings (its options), gives them to every node, and refuses a parameter file whose
per-node value would contradict them (:func:`contradictions`): a simulator at 20 Hz beside agents at 10 Hz, or
robots named ``r0..`` beside agents named ``fb0..``, gives a run in which every robot is failed. The simulator,
the agents, the bag summary and the offline runner read the same definitions.
"""
from __future__ import annotations

ROBOT_PREFIX = "fb"          # the robots are fb0, fb1, ... (one namespace each)
DEFAULT_TICK_RATE = 10.0     # [Hz] ticks per simulated second (ARGoS examples' 10 Hz)


def robot_names(count: int, prefix: str = ROBOT_PREFIX) -> list[str]:
    """The names of a run's ``count`` robots: ``fb0 .. fb{count-1}``."""
    return [robot_name(i, prefix) for i in range(count)]


def robot_name(index: int, prefix: str = ROBOT_PREFIX) -> str:
    return f"{prefix}{index}"


def brief(names, limit: int = 12) -> str:
    """Robot names for one line of a summary: the first ``limit``, then how many more (500 names are no line)."""
    names = list(names)
    more = len(names) - limit
    return ", ".join(names[:limit]) + (f", ... ({more} more)" if more > 0 else "")


def robot_index(name: str, prefix: str = ROBOT_PREFIX) -> int | None:
    """The index of a robot named by the contract (``fb12`` -> 12); None for any other name."""
    rest = name[len(prefix):]
    return int(rest) if name.startswith(prefix) and rest.isdigit() else None


# node -> {parameter: the launcher option that sets it for every node of the run}
RUN_WIDE = {
    "swarm_sim": {"tick_rate": "--tick-rate", "num_robots": "--robots", "robot_names": "--robots",
                  "robot_prefix": "(the robots are fb0, fb1, ...)", "seed": "--seed", "duration": "--duration",
                  "mode": "--mode", "rate_factor": "--rate-factor"},
    "agent": {"tick_rate": "--tick-rate", "num_robots": "--robots"},
}


def run_values(tick_rate: float, robots: int, seed: int, duration: float, mode: str, rate_factor: float) -> dict:
    """{node: {parameter: value}} of the run-wide settings, as the launcher gives them to every node."""
    return {"swarm_sim": {"tick_rate": float(tick_rate), "num_robots": int(robots), "robot_names": [""],
                          "robot_prefix": ROBOT_PREFIX, "seed": int(seed), "duration": float(duration), "mode": mode,
                          "rate_factor": float(rate_factor)},
            "agent": {"tick_rate": float(tick_rate), "num_robots": int(robots)}}


def _same(a, b) -> bool:
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return float(a) == float(b)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    return a == b


def contradictions(node: str, given: dict, values: dict) -> list[str]:
    """The run-wide parameters in ``given`` (one node's parameters from a file) whose value differs from the run's
    (``values``, :func:`run_values`): one sentence each, naming the launcher option that sets it."""
    out = []
    for name, option in RUN_WIDE.get(node, {}).items():
        if name in given and not _same(given[name], values[node][name]):
            out.append(f"{node} parameter '{name}: {given[name]!r}' contradicts the run's {values[node][name]!r}: "
                       f"it is a run-wide setting that every node must share; set it with {option} instead")
    return out
