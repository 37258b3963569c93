"""OddRuGS, the paper's graph search, faithfully (and where the public reference code differs, the paper wins).

* Robots start on consecutive vertices 0..n-1 (the paper's worst case) unless initial indices are given.
* At every step each robot, in turn, stays with probability ``stay`` (paper: 0.2); otherwise it moves to one of
  its two neighbouring vertices that is free, chosen uniformly among the free ones, and stays only when neither is
  free (the paper's rule, and the reference code's). With a minimum spacing, free also means no other robot is
  closer than the spacing to that vertex.
* A configuration (the set of occupied vertices) already visited is not revisited: the step is redrawn, at most
  ``redraws`` times; if every redraw lands on a visited configuration the robots are boxed in and the search ends
  (the reference code loops forever there).
* Cost: :meth:`Problem.cost` (the CoM-to-support-centroid distance by default; the reference code's hull-vertex
  centroid with ``centroid="hull"``). The answer is the *best* configuration seen (the reference code returns the
  last one), with the cost of every step and the first step whose configuration supported the CoM.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from swarm_core import support

from .grasp import greedy_fit
from .problem import Infeasible, Options, Problem


@dataclass
class OddrugsResult:
    indices: list
    cost: float
    history: list = field(default_factory=list)     # cost of the configuration at every step (0 = start)
    path: list = field(default_factory=list)        # the configuration (robot -> vertex) at every step
    first_supported_step: int = -1
    steps: int = 0
    boxed_in: bool = False
    solve_time: float = 0.0


def _neighbours_step(pos: list, k: int, stay: float, rng: np.random.Generator, occupied: set,
                     near: list | None = None) -> list:
    """One step: each robot in turn stays with probability ``stay``, or moves to a uniformly chosen free one of its
    two ring neighbours (with a minimum spacing, ``near[v]`` lists the vertices too close to ``v``, and a vertex is
    free only if none of them holds another robot); it stays when neither is free."""
    new = list(pos)
    occ = set(occupied)
    for r in range(len(new)):
        if rng.random() < stay:
            continue
        here = new[r]
        free = [t for t in ((here + 1) % k, (here - 1) % k)
                if t not in occ and (near is None or not any(o in occ and o != here for o in near[t]))]
        if not free:
            continue
        target = free[0] if len(free) == 1 or free[0] == free[1] else free[int(rng.random() < 0.5)]
        occ.discard(here)
        occ.add(target)
        new[r] = target
    return new


def start_indices(prob: Problem) -> list:
    """The paper's worst case: consecutive vertices from 0 (with a minimum spacing: the next vertex far enough);
    when that cannot place every robot (a tight packing), the greedy placement along the ring from its best start."""
    out = [0]
    for i in range(1, len(prob.vertices)):
        if len(out) == prob.n:
            break
        if prob.spacing_ok(out + [i]):
            out.append(i)
    if len(out) < prob.n and prob.min_spacing > 0:
        out = greedy_fit(prob.vertices, prob.min_spacing)[:prob.n]
    if len(out) < prob.n:
        raise Infeasible(f"cannot place {prob.n} robots {prob.min_spacing} m apart on consecutive vertices")
    return sorted(out)


def oddrugs(prob: Problem, opts: Options, redraws: int = 100, deadline: float | None = None) -> OddrugsResult:
    t0 = time.perf_counter()
    k = len(prob.vertices)
    rng = np.random.default_rng(opts.seed)
    pos = list(opts.initial_indices) if opts.initial_indices else start_indices(prob)
    near = None if prob.conflicts is None else [list(np.flatnonzero(row)) for row in prob.conflicts]
    visited = {frozenset(pos)}
    cost = prob.cost(pos)
    best, best_key = list(pos), prob.key(pos)
    history = [cost]
    path = [list(pos)]
    first = 0 if support.is_viable(prob.vertices[pos], prob.com) else -1
    boxed = False
    step = 0
    for step in range(1, opts.max_steps + 1):
        if deadline is not None and time.perf_counter() > deadline:
            step -= 1
            break
        for _ in range(redraws):
            cand = _neighbours_step(pos, k, opts.stay_probability, rng, set(pos), near)
            conf = frozenset(cand)
            if conf not in visited:
                break
        else:
            boxed = True
            step -= 1
            break
        pos = cand
        visited.add(conf)
        cost = prob.cost(pos)
        history.append(cost)
        path.append(list(pos))
        if first < 0 and support.is_viable(prob.vertices[pos], prob.com):
            first = step
        key = prob.key(pos)
        if key < best_key:
            best, best_key = list(pos), key
    return OddrugsResult(best, prob.cost(best), history, path, first, step, boxed, time.perf_counter() - t0)
