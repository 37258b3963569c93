"""One entry point for both planners: a request's fields in, a complete answer out (pure, no rclpy)."""
from __future__ import annotations

import time
from dataclasses import dataclass, field

from swarm_core import support

from .exact import exact
from .oddrugs import oddrugs
from .problem import Infeasible, PlanError, make_problem


@dataclass
class PlanResult:
    success: bool
    message: str
    algorithm: str = ""
    objective: str = ""
    indices: list = field(default_factory=list)
    positions: list = field(default_factory=list)     # robot centres (footbot grasp) or the chosen vertices [m]
    contacts: list = field(default_factory=list)      # footbot grasp: the payload point each robot touches [m]
    cost: float = float("nan")
    com_error: float = float("nan")
    supported: bool = False
    stability_margin: float = float("nan")
    cost_history: list = field(default_factory=list)
    first_supported_step: int = -1
    steps: int = 0
    gap: float = float("nan")
    lower_bound: float = float("nan")
    proven: bool = False
    load_shares: list = field(default_factory=list)
    solve_time_s: float = 0.0
    grasp: str = ""
    max_robots: int = 0                               # footbot grasp: robots that fit round the payload
    min_spacing: float = 0.0                          # the spacing the plan keeps [m]
    failure_com_error: float = float("nan")           # the worst CoM error after losing any one robot [m]
    failure_margin: float = float("nan")              # the worst stability margin after losing any one robot [m]

    def as_dict(self) -> dict:
        return dict(self.__dict__)


def plan(vertices, com, num_robots, algorithm="oddrugs", objective="com", **kw) -> PlanResult:
    """Validate and solve; a bad or impossible request gives ``success=False`` and the reason, never an exception."""
    t0 = time.perf_counter()
    try:
        prob, opts = make_problem(vertices, com, num_robots, algorithm, objective, **kw)
    except PlanError as exc:
        return PlanResult(False, str(exc), algorithm or "oddrugs", objective or "com",
                          grasp=kw.get("grasp") or "footbot", max_robots=getattr(exc, "fit", 0),
                          solve_time_s=time.perf_counter() - t0)
    try:
        if opts.algorithm == "oddrugs":
            r = oddrugs(prob, opts, deadline=time.perf_counter() + opts.time_limit)
            idx, history, first, steps = r.indices, r.history, r.first_supported_step, r.steps
            gap = lower = float("nan")
            proven = False
            note = f"OddRuGS: best of {steps} steps" + (" (stopped: every neighbour visited)" if r.boxed_in else "")
        else:
            r = exact(prob, opts)
            idx, history, first, steps, gap, lower = r.indices, [], -1, r.nodes, r.gap, r.lower_bound
            proven = r.proven
            note = f"exact ({r.method}): " + ("proven optimal" if proven else
                                              f"not proven, gap {gap:.3g} (lower bound {lower:.3g})")
    except Infeasible as exc:
        return PlanResult(False, str(exc), opts.algorithm, prob.objective, grasp=prob.grasp, max_robots=prob.fit,
                          min_spacing=prob.min_spacing, solve_time_s=time.perf_counter() - t0)
    m = prob.evaluate(idx)
    supported = bool(m.viable)
    if not prob.com_inside:
        note += "; the CoM lies outside the payload, so no grasp can support it"
    elif not supported:
        note += "; the CoM is not inside the support polygon"
    contacts = prob.contacts[idx].tolist() if prob.contacts is not None else []
    f_err, f_margin = support.single_failure(prob.vertices[list(idx)], prob.com, prob.centroid)
    return PlanResult(
        True, note, opts.algorithm, prob.objective, [int(i) for i in idx], prob.vertices[idx].tolist(), contacts,
        float(prob.cost(idx)), float(m.com_error), supported, float(m.stability_margin), [float(c) for c in history],
        int(first), int(steps), float(gap), float(lower), bool(proven), [float(s) for s in m.load_shares],
        time.perf_counter() - t0, prob.grasp, prob.fit, prob.min_spacing, float(f_err), float(f_margin))

