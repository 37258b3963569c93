"""One entry point for both planners: a request's fields in, a complete answer out (pure, no rclpy)."""
from __future__ import annotations

import time
from dataclasses import dataclass, field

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
    positions: list = field(default_factory=list)
    cost: float = float("nan")
    com_error: float = float("nan")
    supported: bool = False
    stability_margin: float = float("nan")
    cost_history: list = field(default_factory=list)
    first_supported_step: int = -1
    steps: int = 0
    gap: float = float("nan")
    load_shares: list = field(default_factory=list)
    solve_time_s: float = 0.0

    def as_dict(self) -> dict:
        return dict(self.__dict__)


def plan(vertices, com, num_robots, algorithm="oddrugs", objective="com", **kw) -> PlanResult:
    """Validate and solve; a bad request gives ``success=False`` and the reason, never an exception."""
    t0 = time.perf_counter()
    try:
        prob, opts = make_problem(vertices, com, num_robots, algorithm, objective, **kw)
    except PlanError as exc:
        return PlanResult(False, str(exc), algorithm or "oddrugs", objective or "com")
    try:
        if opts.algorithm == "oddrugs":
            r = oddrugs(prob, opts, deadline=time.perf_counter() + opts.time_limit)
            idx, history, first, steps, gap = r.indices, r.history, r.first_supported_step, r.steps, float("nan")
            note = f"OddRuGS: best of {steps} steps" + (" (stopped: every neighbour visited)" if r.boxed_in else "")
        else:
            r = exact(prob, opts)
            idx, history, first, steps, gap = r.indices, [], -1, r.nodes, r.gap
            note = f"exact ({r.method}): " + ("proven optimal" if gap == 0 else f"gap {gap:.3g}")
    except Infeasible as exc:
        return PlanResult(False, str(exc), opts.algorithm, prob.objective, solve_time_s=time.perf_counter() - t0)
    m = prob.evaluate(idx)
    supported = bool(m.viable)
    if not prob.com_inside:
        note += "; the CoM lies outside the payload, so no grasp can support it"
    elif not supported:
        note += "; the CoM is not inside the support polygon"
    return PlanResult(
        True, note, opts.algorithm, prob.objective, [int(i) for i in idx],
        prob.vertices[idx].tolist(), float(prob.cost(idx)), float(m.com_error), supported,
        float(m.stability_margin), [float(c) for c in history], int(first), int(steps), float(gap),
        [float(s) for s in m.load_shares], time.perf_counter() - t0)
