"""A validated planning problem and the objective every planner optimises (one implementation: swarm_core.support)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from swarm_core import support
from swarm_core.payload import PayloadError, make_payload

from . import grasp as grasping

ALGORITHMS = ("oddrugs", "exact")
OBJECTIVES = ("com", "load", "robust")
GRASPS = ("footbot", "vertices")   # robot centres round the outline (executable) | the listed vertices themselves
# limits of one request (documented in the README): bigger requests are refused with this reason
MAX_VERTICES = 2000
MAX_ROBOTS = 200
MAX_STEPS = 1_000_000
MAX_TIME_LIMIT = 120.0
DEFAULT_STEPS = 1000
DEFAULT_STAY = 0.2
DEFAULT_TIME_LIMIT = 30.0
# the exact planner on a tight swarm (more than TIGHT_SHARE of the robots that fit on the default candidates) plans
# on candidates at most min_spacing / FINE_STEPS apart: on coarse ones every robot takes a whole number of candidate
# steps of room, and a swarm that fills the outline has no slack left to move its centroid (issue #24)
TIGHT_SHARE = 2 / 3
FINE_STEPS = 8


class PlanError(ValueError):
    """A request that cannot be planned; the message names the problem."""


class Infeasible(PlanError):
    """A valid request with no solution (e.g. no placement keeps the minimum spacing); ``fit``: how many robots
    could be placed, when known."""

    def __init__(self, message: str, fit: int = 0):
        super().__init__(message)
        self.fit = fit


@dataclass
class Problem:
    vertices: np.ndarray
    com: np.ndarray
    n: int
    objective: str = "com"
    centroid: str = "points"
    min_spacing: float = 0.0
    com_inside: bool = True
    grasp: str = "vertices"
    contacts: np.ndarray | None = None    # footbot grasp: the payload point each candidate's robot touches
    fit: int = 0                          # footbot grasp: robots placed greedily at the spacing (a feasible count)

    def evaluate(self, idx) -> support.SupportMetrics:
        return support.evaluate(self.vertices[list(idx)], self.com, self.centroid)

    def cost(self, idx) -> float:
        return support.objective(self.vertices[list(idx)], self.com, self.objective, self.centroid)

    def key(self, idx) -> tuple:
        """Order of preference: lower objective, then (ties) larger stability margin."""
        pts = self.vertices[list(idx)]
        return (round(self.cost(idx), 12), -round(support.stability_margin(pts, self.com), 12))

    @cached_property
    def distances(self) -> np.ndarray | None:
        """k x k distances between the candidates, when a minimum spacing applies (else None)."""
        return grasping.pairwise_distances(self.vertices) if self.min_spacing > 0 else None

    @cached_property
    def conflicts(self) -> np.ndarray | None:
        """k x k: two distinct candidates closer than the minimum spacing (None without one). Every planner's
        spacing test is this one matrix."""
        if self.distances is None:
            return None
        c = self.distances < self.min_spacing - 1e-12
        np.fill_diagonal(c, False)
        return c

    def spacing_ok(self, idx) -> bool:
        if self.min_spacing <= 0 or len(idx) < 2:
            return True
        idx = list(idx)
        return not bool(self.conflicts[np.ix_(idx, idx)].any())


@dataclass
class Options:
    algorithm: str = "oddrugs"
    max_steps: int = DEFAULT_STEPS
    stay_probability: float = DEFAULT_STAY
    seed: int = 0
    initial_indices: list = field(default_factory=list)
    time_limit: float = DEFAULT_TIME_LIMIT


def make_problem(vertices, com, n, algorithm="oddrugs", objective="com", centroid="points", max_steps=0,
                 stay_probability=float("nan"), seed=0, initial_indices=(), min_spacing=0.0,
                 time_limit=0.0, grasp="footbot", robot_radius=grasping.DEFAULT_RADIUS,
                 clearance=grasping.DEFAULT_CLEARANCE, candidate_spacing=0.0) -> tuple[Problem, Options]:
    """Check every field of a request; raise :class:`PlanError` naming the first problem found.

    ``grasp="footbot"``: ``vertices`` is the payload outline and the candidates are robot centres round it
    (:mod:`oddrugs_planner.grasp`), at least 2 ``robot_radius`` + ``clearance`` apart; ``"vertices"``: the robots
    stand on the given vertices (the paper's abstract setting)."""
    algorithm = algorithm or "oddrugs"
    objective = objective or "com"
    centroid = centroid or "points"
    grasp = grasp or "footbot"
    if algorithm not in ALGORITHMS:
        raise PlanError(f"unknown algorithm {algorithm!r}; choose one of {', '.join(ALGORITHMS)}")
    if objective not in OBJECTIVES:
        raise PlanError(f"unknown objective {objective!r}; choose one of {', '.join(OBJECTIVES)}")
    if centroid not in support.CENTROID_METHODS:
        raise PlanError(f"unknown centroid {centroid!r}; choose one of {', '.join(support.CENTROID_METHODS)}")
    if grasp not in GRASPS:
        raise PlanError(f"unknown grasp {grasp!r}; choose one of {', '.join(GRASPS)}")
    v = np.asarray(vertices, dtype=float).reshape(-1, 2) if len(vertices) else np.zeros((0, 2))
    if len(v) > MAX_VERTICES:
        raise PlanError(f"too many vertices: {len(v)} (the limit is {MAX_VERTICES})")
    c = np.asarray(com, dtype=float).reshape(-1)[:2]
    if not np.all(np.isfinite(c)):
        raise PlanError(f"the CoM is not finite: {c.tolist()}")
    try:
        payload = make_payload(v, c, com_tolerance=None)
    except PayloadError as exc:
        raise PlanError(f"bad payload: {exc}") from None
    if len(payload.vertices) != len(v):
        raise PlanError("bad payload: the last vertex repeats the first; give each vertex once")
    # keep the caller's vertex order (make_payload may reverse a clockwise outline): indices refer to the request
    if n < 1:
        raise PlanError(f"the number of robots must be at least 1, got {n}")
    if objective == "robust" and n < 2:
        raise PlanError("objective robust needs at least 2 robots (it plans for the loss of any one)")
    if n > MAX_ROBOTS:
        raise PlanError(f"too many robots: {n} (the limit is {MAX_ROBOTS})")
    if not math.isfinite(min_spacing) or min_spacing < 0:
        raise PlanError(f"the minimum spacing must be a non-negative number of metres, got {min_spacing}")
    contacts, fit = None, 0
    if grasp == "footbot":
        if not (math.isfinite(robot_radius) and robot_radius > 0):
            raise PlanError(f"the robot radius must be a positive number of metres, got {robot_radius}")
        if not (math.isfinite(clearance) and clearance >= 0):
            raise PlanError(f"the clearance must be a non-negative number of metres, got {clearance}")
        if not (math.isfinite(candidate_spacing) and candidate_spacing >= 0):
            raise PlanError(f"the candidate spacing must be a non-negative number of metres, got {candidate_spacing}")
        grown = payload.polygon.buffer(robot_radius + clearance).exterior.length
        if candidate_spacing > 0 and grown / candidate_spacing > MAX_VERTICES:
            raise PlanError(f"candidate spacing {candidate_spacing} m gives {grown / candidate_spacing:.0f} "
                            f"candidates (the limit is {MAX_VERTICES})")
        outline = v
        min_spacing = max(float(min_spacing), grasping.spacing_for(robot_radius, clearance))
        # the default 128 candidates, or (for a swarm that packs the outline tightly) finer ones
        for count in (grasping.DEFAULT_CANDIDATES, grasping.DENSE_CANDIDATES):
            v, contacts = grasping.candidates(outline, robot_radius, clearance, candidate_spacing, count)
            fit = len(grasping.greedy_fit(v, min_spacing))
            if fit >= n or candidate_spacing > 0:
                break
        if n > fit:
            raise Infeasible(f"{n} robots of radius {robot_radius:g} m do not fit round this payload "
                             f"{min_spacing:.3f} m apart: {fit} fit (placed along it; no more than "
                             f"{grasping.perimeter_bound(v, min_spacing)} could)", fit)
        if algorithm == "exact" and candidate_spacing == 0 and n > TIGHT_SHARE * fit:
            step = max(min_spacing / FINE_STEPS, grown / MAX_VERTICES)
            if step < grown / len(v):
                v, contacts = grasping.candidates(outline, robot_radius, clearance, step)
    if n > len(v):
        raise PlanError(f"more robots ({n}) than vertices ({len(v)}): each robot needs its own vertex")
    if max_steps < 0:
        raise PlanError(f"the step budget must not be negative, got {max_steps}")
    if max_steps > MAX_STEPS:
        raise PlanError(f"step budget too large: {max_steps} (the limit is {MAX_STEPS})")
    stay = DEFAULT_STAY if stay_probability is None or math.isnan(stay_probability) else float(stay_probability)
    if not 0.0 <= stay < 1.0:
        raise PlanError(f"the stay probability must be in [0, 1), got {stay}")
    if not math.isfinite(time_limit) or time_limit < 0:
        raise PlanError(f"the time limit must be a non-negative number of seconds, got {time_limit}")
    if time_limit > MAX_TIME_LIMIT:
        raise PlanError(f"time limit too large: {time_limit} s (the limit is {MAX_TIME_LIMIT:.0f} s)")
    init = [int(i) for i in initial_indices]
    if init:
        if len(init) != n:
            raise PlanError(f"{len(init)} initial indices for {n} robots")
        if len(set(init)) != len(init):
            raise PlanError(f"initial indices must be distinct, got {init}")
        bad = [i for i in init if not 0 <= i < len(v)]
        if bad:
            raise PlanError(f"initial index {bad[0]} is out of range 0..{len(v) - 1}")
    prob = Problem(v, c, int(n), objective, centroid, float(min_spacing), payload.com_inside(), grasp, contacts, fit)
    if init and not prob.spacing_ok(init):
        raise PlanError(f"the initial indices violate the minimum spacing of {min_spacing} m")
    opts = Options(algorithm, int(max_steps) or DEFAULT_STEPS, stay, int(seed), init,
                   float(time_limit) or DEFAULT_TIME_LIMIT)
    return prob, opts
