"""The collective transport's metrics (issue #28), one implementation for the offline loop, the bag summary and the
study (pure: numpy).

Every series is per tick from the start of the run: sim time, the payload's CoM in the world and its yaw, each robot's
force on the payload (the simulator's measurement from the physics: joint and contact impulses over the tick, see
:meth:`swarm_sim.world.World.set_grip`) and whether its gripper holds it. The transport starts at the first tick a
gripper holds; it is measured until the CoM first comes within ``reach`` of the goal (or the end of the run).
"""
from __future__ import annotations

import math

import numpy as np

REACH = 0.10          # [m] the payload's CoM within this of the goal: it got there (the criterion)
MIN_TRAVEL = 0.01     # [m] a rotation per metre over less than this is noise, not a figure


def shares(forces) -> np.ndarray:
    """Each robot's force over the sum of them (all 0 when none applies any)."""
    f = np.asarray(forces, float)
    total = f.sum()
    return f / total if total > 0 else np.zeros_like(f)


def spread(forces) -> float:
    """How unequal the forces are: their coefficient of variation (std / mean; 0 = equal), NaN without any."""
    f = np.asarray(forces, float)
    return float(f.std() / f.mean()) if len(f) and f.mean() > 0 else float("nan")


def path_error(com, start, goals) -> np.ndarray:
    """Each CoM position's distance [m] from the straight way: the segments start -> goal 1 -> goal 2 ..."""
    com = np.asarray(com, float).reshape(-1, 2)
    way = np.vstack([np.asarray(start, float).reshape(1, 2), np.asarray(goals, float).reshape(-1, 2)])
    best = np.full(len(com), np.inf)
    for a, b in zip(way[:-1], way[1:]):
        d = b - a
        n2 = float(d @ d)
        s = np.clip(((com - a) @ d) / n2, 0.0, 1.0) if n2 > 0 else np.zeros(len(com))
        best = np.minimum(best, np.hypot(*(com - (a + s[:, None] * d)).T))
    return best


def start_index(gripped) -> int | None:
    """The index of the transport's start in per-tick series: the last tick before a gripper held the payload (the
    first state with a grip comes after the step the grips shut in), or None (no gripper ever held it)."""
    g = np.asarray(gripped, bool)
    held = np.flatnonzero(g.reshape(len(g), -1).any(axis=1)) if g.size else np.zeros(0, int)
    return max(int(held[0]) - 1, 0) if len(held) else None


def metrics(t, com, yaw, forces, gripped, goals, start_error: float = float("nan"), reach: float = REACH) -> dict:
    """The run's transport metrics (None where there was no transport). ``goals``: the goal, or the waypoints in
    order (the last is where the payload must get); ``start_error``: the CoM error over every live robot at the
    transport's start (the distribution it starts from)."""
    goals = None if goals is None or not len(goals) else np.asarray(goals, float).reshape(-1, 2)
    goal = None if goals is None else goals[-1]
    t = np.asarray(t, float)
    gripped = np.asarray(gripped, bool).reshape(len(t), -1) if len(t) else np.zeros((0, 0), bool)
    k0 = start_index(gripped)
    if goal is None or k0 is None:
        return {"transport_start_s": None}
    com = np.asarray(com, float).reshape(-1, 2)
    yaw = np.unwrap(np.asarray(yaw, float))
    forces = np.asarray(forces, float).reshape(len(t), -1)
    dist = np.hypot(com[:, 0] - goal[0], com[:, 1] - goal[1])
    there = np.flatnonzero((dist <= reach) & (np.arange(len(t)) >= k0))
    k1 = int(there[0]) if len(there) else len(t) - 1
    way = com[k0:k1 + 1]
    travelled = float(np.hypot(*np.diff(way, axis=0).T).sum()) if len(way) > 1 else 0.0
    turned = float(np.abs(np.diff(yaw[k0:k1 + 1])).sum()) if k1 > k0 else 0.0
    push = forces[k0:k1 + 1]
    users = gripped[k0:k1 + 1].any(axis=0) | (push > 0).any(axis=0)
    mean = push.mean(axis=0) if len(push) else np.zeros(forces.shape[1])
    err = path_error(way, com[k0], goals)
    return {
        "transport_start_s": float(t[k0]),
        "transport_start_com_error_m": None if not math.isfinite(start_error) else float(start_error),
        "goal": [float(goal[0]), float(goal[1])],
        "waypoints": len(goals),
        "goal_reached": bool(len(there)),
        "time_to_goal_s": float(t[k1] - t[k0]) if len(there) else None,
        "final_goal_distance_m": float(dist[-1]),
        "path_error_max_m": float(err.max()) if len(err) else 0.0,
        "path_error_mean_m": float(err.mean()) if len(err) else 0.0,
        "travelled_m": travelled,
        "rotation_deg": float(math.degrees(yaw[k1] - yaw[k0])),
        "rotation_deg_per_m": float(math.degrees(turned) / travelled) if travelled >= MIN_TRAVEL else None,
        "robots_gripping": int(gripped[k0:k1 + 1].any(axis=0).sum()),
        "mean_force_n": {int(i): float(mean[i]) for i in np.flatnonzero(users)},
        "mean_total_force_n": float(push.sum(axis=1).mean()) if len(push) else 0.0,
        "force_shares": {int(i): float(s) for i, s in enumerate(shares(mean)) if users[i]},
        "force_spread": spread(mean[users]) if users.any() else None,
        "peak_force_n": float(push.max()) if push.size else 0.0,
    }


def named(m: dict, names) -> dict:
    """``metrics`` with robot names for the per-robot entries (JSON-ready)."""
    out = dict(m)
    for key in ("mean_force_n", "force_shares"):
        if key in out:
            out[key] = {names[i]: v for i, v in out[key].items()}
    return out


# ---- the task: where the payload must go (swarm-launch --goal / --goal-file) ------------------------------------
class GoalError(ValueError):
    """A goal that names no place: one line saying why."""


def parse_goal(text: str) -> tuple[float, float]:
    """``"X,Y"`` [m, world frame] -> (x, y)."""
    parts = str(text).replace(" ", "").split(",")
    try:
        x, y = (float(v) for v in parts)
    except ValueError:
        raise GoalError(f"a goal is X,Y in metres (world frame), got {text!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise GoalError(f"a goal must be finite, got {text!r}")
    return x, y


def load_goal_file(path) -> list[tuple[float, float]]:
    """A YAML or JSON file of waypoints: a list of [x, y] (or ``{waypoints: [[x, y], ...]}``), in order, the last
    one the goal."""
    from .usage import read_yaml
    data = read_yaml(path, GoalError)
    if isinstance(data, dict):
        data = data.get("waypoints")
    if not isinstance(data, list) or not data:
        raise GoalError(f"{path}: expected a list of [x, y] waypoints (or 'waypoints: [[x, y], ...]')")
    out = []
    for k, p in enumerate(data):
        if not (isinstance(p, (list, tuple)) and len(p) == 2 and all(isinstance(v, (int, float)) for v in p)):
            raise GoalError(f"{path}: waypoint {k} must be [x, y] in metres, got {p!r}")
        if not all(math.isfinite(v) for v in p):
            raise GoalError(f"{path}: waypoint {k} must be finite, got {p!r}")
        out.append((float(p[0]), float(p[1])))
    return out


def too_weak(world) -> str:
    """A transport run's warning when the swarm's motors together cannot overcome the payload's ground friction
    (it will never move), or ''."""
    if world.goal is None:
        return ""
    pull = world.n * world.config.max_force
    if pull > world.friction[0]:
        return ""
    return (f"the swarm cannot move this payload: {world.n} foot-bots x {world.config.max_force:g} N = {pull:g} N "
            f"against {world.friction[0]:.0f} N of ground friction (lower ground_friction or payload_mass, or add "
            "robots)")


def simulator_parameters(goals) -> dict:
    """The simulator's parameters of a transport run to ``goals`` [(x, y), ...] (the launcher's and the study's):
    the goal beacon and its waypoints, and the transport's ground (:data:`TRANSPORT_PHYSICS`)."""
    (x, y), rest = goals[0], goals[1:]
    return {"goal_x": float(x), "goal_y": float(y),
            "goal_waypoints": [float(v) for p in rest for v in p] or [float("nan")], **TRANSPORT_PHYSICS}


# The ground of a transport run: a payload the swarm can slide. Coulomb coefficient 0.3 (a plastic crate on a hard
# floor): 60-92 N for the presets at 40 kg/m^2 (20-31 kg), against the 150 N of ten foot-bots (15 N each); the
# distribution-only runs keep 1.0 (200-300 N: nothing the swarm does moves it). friction_points: the plate model,
# so that a sliding payload turns under a torque (swarm_sim.config).
TRANSPORT_PHYSICS = {"ground_friction": 0.3, "friction_points": 25}
