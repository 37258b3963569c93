"""Generated user cases and the invariants every run must satisfy, whatever the case (issue #24).

The presets are symmetric, centred and sized for 10 robots; users bring payload files with their CoM off the frame's
origin, rotated and offset frames, non-convex outlines, their own swarm sizes, parameter files and faults. A
:class:`Case` is drawn from a seed (:func:`generate`), run in the pure closed loop (:func:`run_offline`, the world
and one controller per robot, as the graph runs them) or written out for the launcher (:func:`write_files`), and
checked against invariants that hold for any case (:func:`check_offline`, :func:`check_states`).

``make fuzz N=200`` runs many seeds (tests/test_generated_cases.py) and pytest lists the failing ones by seed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import shapely
import yaml
from shapely.geometry import Point, Polygon

from oddrugs_planner import grasp
from swarm_core import footbot, invariants, run, support
from swarm_core.payload import Payload, make_payload

METHODS = ("potential", "potential-refine", "oddrugs", "hybrid")
# methods that keep looking for a place on the outline until every live robot carries (the others are the paper's
# method, which ends where its last dispersion leaves it, and slot following, which holds the planned slot)
CARRYING_METHODS = ("potential-refine", "hybrid")
OVERLAP_TOLERANCE = 0.004     # [m] pymunk's contacts may sink this far (collision slop, stiff drives)
CARRY_BY = 120.0              # [s] a run this long must end with every live robot carrying (planned slots take time)


@dataclass
class Case:
    seed: int
    payload: Payload
    kind: str                     # how the outline was drawn
    robots: int
    method: str
    duration: float
    fault: str | None = None      # ROBOT:KIND@T as swarm-launch --fault takes it
    agent_params: dict = field(default_factory=dict)
    sim_params: dict = field(default_factory=dict)

    def describe(self) -> str:
        return (f"seed {self.seed}: {self.kind} payload ({len(self.payload.vertices)} vertices, CoM "
                f"{np.round(self.payload.com, 3).tolist()}, size {self.payload.size:.2f} m), {self.robots} robots, "
                f"{self.method}, {self.duration:g} s" + (f", fault {self.fault}" if self.fault else "")
                + (f", agent {self.agent_params}" if self.agent_params else "")
                + (f", sim {self.sim_params}" if self.sim_params else ""))


def _outline(rng) -> tuple[str, np.ndarray]:
    """A valid simple polygon about the origin, convex or not, 0.25-0.9 m across its half-size."""
    size = rng.uniform(0.25, 0.9)
    kind = rng.choice(["convex", "star", "L", "two discs", "rectangle"])
    if kind == "convex":
        pts = rng.normal(size=(12, 2)) * size
        v = np.asarray(shapely.MultiPoint(pts).convex_hull.exterior.coords)[:-1]
    elif kind == "star":              # non-convex: radii jittered round a circle
        k = int(rng.integers(5, 9))
        a = np.sort(rng.uniform(0, 2 * np.pi, 2 * k))
        r = size * np.where(np.arange(2 * k) % 2, rng.uniform(0.55, 0.8, 2 * k), 1.0)
        v = np.c_[r * np.cos(a), r * np.sin(a)]
    elif kind == "L":
        w, h = size * rng.uniform(1.2, 2.0), size * rng.uniform(1.2, 2.0)
        t = rng.uniform(0.35, 0.6)
        v = np.array([[0, 0], [w, 0], [w, t * h], [t * w, t * h], [t * w, h], [0, h]]) - [w / 2, h / 2]
    elif kind == "two discs":
        r = size * rng.uniform(0.45, 0.6)
        d = r * rng.uniform(0.9, 1.6)
        v = np.asarray(shapely.union(Point(-d / 2, 0).buffer(r, quad_segs=8),
                                     Point(d / 2, 0).buffer(r, quad_segs=8)).exterior.coords)[:-1]
    else:
        w, h = size * rng.uniform(0.8, 2.0), size * rng.uniform(0.5, 1.5)
        v = np.array([[-w, -h], [w, -h], [w, h], [-w, h]]) / 2
    poly = Polygon(v)
    if not poly.is_valid or poly.area < 0.02:
        return _outline(rng)
    return str(kind), v


def generate(seed: int, max_robots: int = 12, durations=(60.0, 120.0)) -> Case:
    """A user case from ``seed``: an outline in a rotated and offset frame, its CoM anywhere inside it (not at the
    frame's origin), a swarm that fits round it, a method, sometimes a fault and some parameters."""
    rng = np.random.default_rng([seed, 24])
    kind, v = _outline(rng)
    poly = Polygon(v)
    x0, y0, x1, y1 = poly.bounds
    while True:                       # the CoM: a random point inside (a user's measured CoM), away from the rim
        c = rng.uniform((x0, y0), (x1, y1))
        if poly.buffer(-0.02).covers(Point(*c)):
            break
    angle, offset = rng.uniform(-np.pi, np.pi), rng.uniform(-1.0, 1.0, 2)
    rot = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    payload = make_payload(v @ rot.T + offset, c @ rot.T + offset, name=f"case{seed}")
    fit = grasp.fit_count(payload.vertices)
    robots = int(rng.integers(1, max(2, min(fit, max_robots)) + 1))
    method = str(rng.choice(METHODS))
    duration = float(rng.choice(durations))
    fault = None
    if robots >= 4 and rng.random() < 0.35:
        fault = f"fb{int(rng.integers(robots))}:{rng.choice(['stop', 'remove'])}@{int(rng.integers(5, 25))}"
    agent = {}
    if rng.random() < 0.5:            # a valid parameter file: documented parameters, sensible values
        agent["approach_speed"] = round(float(rng.uniform(0.06, 0.14)), 3)
    sim = {}
    if rng.random() < 0.3:
        sim["rab_range_noise"] = round(float(rng.uniform(0.0, 0.01)), 4)
    return Case(seed, payload, kind, robots, method, duration, fault, agent, sim)


def write_files(case: Case, folder: Path) -> tuple[Path, Path]:
    """The case as a user writes it: a payload file and a parameter file (-> their paths)."""
    folder.mkdir(parents=True, exist_ok=True)
    pf = folder / f"case{case.seed}.yaml"
    pf.write_text(yaml.safe_dump({"name": f"case{case.seed}", "vertices": case.payload.vertices.tolist(),
                                  "com": case.payload.com.tolist()}))
    params = {"/**/agent": {"ros__parameters": dict(case.agent_params) or {"status_period": 1.0}}}
    if case.sim_params:
        params["swarm_sim"] = {"ros__parameters": dict(case.sim_params)}
    qf = folder / f"case{case.seed}.params.yaml"
    qf.write_text(yaml.safe_dump(params))
    return pf, qf


def run_offline(case: Case, record_every: int = 1):
    """The case in the pure closed loop (swarm_studies.offline): -> (OfflineRun, ground truths every
    ``record_every`` ticks, the last included)."""
    from swarm_sim.config import WorldConfig
    from swarm_studies import offline
    m = __import__("swarm_agent.methods", fromlist=["get"]).get(case.method)
    goals = offline.plan_goals(case.payload, case.robots, seed=case.seed) if m.needs_plan else None
    cfg = WorldConfig(seed=case.seed, publish_odom=goals is not None or m.needs_odometry, **case.sim_params)
    truths = []
    out = offline.run(case.payload, case.robots, case.duration, seed=case.seed, params=case.agent_params,
                      goals=goals, config=cfg, method=case.method, fault_specs=[case.fault] if case.fault else (),
                      observe=lambda w, g: truths.append(g) if g.tick % record_every == 0 else None)
    truths.append(out.world.state())
    return out, truths


def overlaps(payload_world_poly, poses, present) -> list[str]:
    """Robots that sink into the payload or into each other deeper than :data:`OVERLAP_TOLERANCE`."""
    p = np.asarray(poses, float)[np.asarray(present, bool), :2]
    bad = []
    rim = shapely.distance(payload_world_poly, shapely.points(p)) - footbot.RADIUS
    if len(rim) and rim.min() < -OVERLAP_TOLERANCE:
        bad.append(f"a robot {-rim.min() * 1000:.1f} mm inside the payload")
    if len(p) > 1:
        d = np.hypot(*(p[:, None, :] - p[None, :, :]).transpose(2, 0, 1))
        d[np.diag_indices(len(p))] = np.inf
        if d.min() < 2 * footbot.RADIUS - OVERLAP_TOLERANCE:
            bad.append(f"two robots {(2 * footbot.RADIUS - d.min()) * 1000:.1f} mm into each other")
    return bad


def world_polygon(payload: Payload, pose) -> Polygon:
    x, y, a = pose
    c, s = math.cos(a), math.sin(a)
    return Polygon(payload.vertices @ np.array([[c, s], [-s, c]]) + (x, y))


def recomputed(payload: Payload, pose, poses, live, contact_tolerance: float = 0.02):
    """The metrics of one tick recomputed from the poses alone: (contact, CoM in the world, CoM error, viable,
    load shares, CoM error over every live robot). (Generated cases have no malicious agents: every robot on the
    field and not stopped is live, and may carry.)"""
    poly = world_polygon(payload, pose)
    x, y, a = pose
    c, s = math.cos(a), math.sin(a)
    com = np.array([x + c * payload.com[0] - s * payload.com[1], y + s * payload.com[0] + c * payload.com[1]])
    p = np.asarray(poses, float).reshape(-1, 3)[:, :2]
    live = np.asarray(live, bool)
    contact = (shapely.distance(poly, shapely.points(p)) - footbot.RADIUS <= contact_tolerance) & live
    shares = np.zeros(len(p))
    if contact.any():
        m = support.evaluate(p[contact], com)
        err, viable = m.com_error, m.viable
        shares[contact] = m.load_shares
    else:
        err, viable = float("nan"), False
    live_hull = shapely.MultiPoint(p[live]).convex_hull if live.any() else None
    live_viable = bool(live_hull is not None and live_hull.buffer(1e-9).covers(shapely.Point(*com)))
    return contact, com, err, viable, shares, (invariants.live_com_error(p[live], com), live_viable)


def _close(a, b, tol=1e-6) -> bool:
    return (math.isnan(a) and math.isnan(b)) or abs(a - b) <= tol


def check_truth(case: Case, g) -> list[str]:
    """One tick's ground truth against the invariants: no overlap; metrics equal a recomputation from its poses."""
    problems = [f"t {g.t:.1f}: {x}" for x in overlaps(world_polygon(case.payload, g.payload_pose), g.poses, g.present)]
    contact, com, err, viable, shares, (live_err, live_viable) = recomputed(case.payload, g.payload_pose, g.poses,
                                                                            g.live)
    # a robot right at the contact tolerance may fall either side of it in two computations
    if not np.array_equal(contact, g.contact):
        problems.append(f"t {g.t:.1f}: contact {list(g.contact)} != recomputed {list(contact)}")
    elif not (_close(err, g.com_error) and viable == g.viable and np.allclose(shares, g.load_shares, atol=1e-6)
              and _close(live_err, g.live_com_error) and live_viable == g.live_viable
              and np.allclose(com, g.com, atol=1e-9)):
        problems.append(f"t {g.t:.1f}: metrics ({g.com_error}, {g.viable}, {g.live_com_error}, {g.live_viable}) != "
                        f"recomputed ({err}, {viable}, {live_err}, {live_viable})")
    return problems


def check_offline(case: Case, out, truths) -> list[str]:
    """Every invariant of a finished pure run; -> the problems found (empty: the case passes)."""
    problems = []
    g0 = truths[0]
    touched = False
    for g in truths:
        problems += check_truth(case, g)
        here = g.poses[np.asarray(g.present, bool), :2]
        rim = shapely.distance(world_polygon(case.payload, g.payload_pose), shapely.points(here)) - footbot.RADIUS
        touched = touched or bool(len(rim) and rim.min() <= 0.005)     # (within a contact's reach)
        moved, turned = invariants.drift(g0.payload_pose, g.payload_pose, case.payload.com)
        if not touched and (moved > 1e-9 or turned > 1e-9):
            problems.append(f"t {g.t:.1f}: the untouched payload moved {moved * 1000:.3f} mm")
        if invariants.drift_exceeded(moved, turned):
            problems.append(f"t {g.t:.1f}: the payload moved {moved * 1000:.1f} mm, turned {turned:.3f} rad")
    end = truths[-1]
    idle = [n for n, live, c in zip(end.names, end.live, end.contact) if live and not c]
    if case.method in CARRYING_METHODS and case.duration >= CARRY_BY and idle and \
            case.robots <= grasp.fit_count(case.payload.vertices):
        problems.append(f"live robots that do not carry at the end: {idle}")
    return list(dict.fromkeys(problems))[:10]


def check_states(case: Case, states) -> list[str]:
    """SwarmState messages (a run over DDS, from its bag) against the same invariants."""
    problems = []
    for m in states:
        pose = (m.payload_pose.x, m.payload_pose.y, m.payload_pose.theta)
        poses = [(p.x, p.y, p.theta) for p in m.poses]
        live = [s == 0 for s in m.status]
        present = [s not in (2, 3) for s in m.status]
        problems += [f"tick {m.tick}: {x}" for x in overlaps(world_polygon(case.payload, pose), poses, present)]
        contact, com, err, viable, shares, (live_err, live_viable) = recomputed(case.payload, pose, poses, live)
        if not np.array_equal(contact, np.asarray(m.contact, bool)):
            problems.append(f"tick {m.tick}: contact differs from a recomputation")
        elif not (_close(err, m.com_error) and viable == m.viable and _close(live_err, m.live_com_error)
                  and live_viable == m.live_viable and np.allclose(shares, m.load_shares, atol=1e-6)):
            problems.append(f"tick {m.tick}: metrics differ from a recomputation ({m.com_error} vs {err})")
    return list(dict.fromkeys(problems))[:10]


def robot_names(case: Case) -> list[str]:
    return run.robot_names(case.robots)
