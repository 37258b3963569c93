"""The exact planner: the global optimum of the planning objective over all placements of n robots on distinct
vertices (optionally at least ``min_spacing`` apart), with a proof.

For the project's objective (``com`` with the ``points`` centroid) the cost of a set S is ``|sum(S) - n c| / n``,
a nearest-sum problem, solved in this order:

1. if C(k, n) is small: exhaustive enumeration (proven);
2. an incumbent from a vectorised best-swap local search, at least ``MIN_RESTARTS`` random restarts and more for
   up to a quarter of the time limit (at most ``SEARCH_SECONDS``): the answer is never worse than that; if it
   reaches 0 it is optimal;
3. if both halves are small: meet in the middle: every set splits into an a-subset and a b-subset; a KD-tree (scipy)
   over the larger half's sums finds, for each subset of the smaller half, the nearest complements, skipping
   overlapping or too-close ones (proven);
4. otherwise, or when the time left is too short for it: depth-first branch and bound whose bound projects the
   remaining choices on 8 directions (the sum of the m remaining points lies between the m smallest and m largest
   projections), until the time limit; the smallest bound of the open nodes is then a proven lower bound.

The minimum spacing is part of every step (start sets, swaps, halves, branches), not a filter after it.

Other objectives (``load``, the ``hull`` centroid) are not sums: exhaustive when small, otherwise local search; a
``load`` optimum of 0 is proven whenever the ``com`` optimum is 0 (equal shares exactly when the centroid is on the
CoM). Every answer carries a proven ``lower_bound`` on the optimum and ``gap = cost - lower_bound`` (0 = proven
optimal); the lower bound is 0 only when nothing better is proven, and the method says which case it is.
"""
from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from .problem import Infeasible, Options, Problem

EXHAUSTIVE_LIMIT = 400_000        # sets enumerated for the nearest-sum objective (vectorised)
EXHAUSTIVE_LIMIT_SLOW = 20_000    # sets enumerated for the other objectives (one support evaluation each)
MITM_LIMIT = 3_000_000           # subsets in the larger half of meet in the middle
MITM_SECONDS_PER_SET = 2.5e-6    # measured build + query cost per subset: skip it when the time left is shorter
MIN_RESTARTS = 50                # local-search restarts before anything else (the answer is never worse)
SEARCH_SHARE = 0.25              # share of the time limit the local search may use past MIN_RESTARTS ...
SEARCH_SECONDS = 1.0             # ... but no more than this: then the proofs get the time
ZERO = 1e-12


@dataclass
class ExactResult:
    indices: list
    cost: float
    gap: float
    nodes: int
    method: str
    solve_time: float = 0.0
    lower_bound: float = 0.0

    @property
    def proven(self) -> bool:
        return self.gap <= ZERO


def _combos(k: int, r: int, limit: int) -> np.ndarray | None:
    if math.comb(k, r) > limit:
        return None
    if r == 0:
        return np.zeros((1, 0), dtype=np.int32)
    return np.fromiter(itertools.chain.from_iterable(itertools.combinations(range(k), r)), dtype=np.int32,
                       count=math.comb(k, r) * r).reshape(-1, r)


def _spacing_mask(sets: np.ndarray, dist: np.ndarray | None, s: float) -> np.ndarray:
    if dist is None or sets.shape[1] < 2:
        return np.ones(len(sets), bool)
    ok = np.ones(len(sets), bool)
    for i, j in itertools.combinations(range(sets.shape[1]), 2):
        ok &= dist[sets[:, i], sets[:, j]] >= s - 1e-12
    return ok


class _Sums:
    """The nearest-sum view of the ``com``/``points`` objective."""

    def __init__(self, prob: Problem):
        self.p = prob.vertices
        self.n = prob.n
        self.target = prob.n * prob.com
        self.s = prob.min_spacing
        self.dist = prob.distances                # None without a minimum spacing
        self.conflict = prob.conflicts

    def cost(self, sets: np.ndarray) -> np.ndarray:
        sums = self.p[sets].sum(axis=1)
        return np.hypot(*(sums - self.target).T) / self.n


def _local_search(prob: Problem, rng, deadline: float, soft_deadline: float, sums: _Sums | None,
                  min_restarts: int = MIN_RESTARTS):
    """Best-improvement single swaps from random feasible starts: at least ``min_restarts`` restarts (unless the
    hard ``deadline`` comes first), more until ``soft_deadline``. Returns (best set, restarts, evaluations)."""
    best, best_key, evals, r = None, None, 0, 0
    conflict = prob.conflicts
    while True:
        now = time.perf_counter()
        if best is not None and (now > deadline or (r >= min_restarts and now > soft_deadline)):
            break
        if best is None and now > deadline and r > 0:
            break
        r += 1
        cur = _random_feasible(prob, rng, conflict)
        if cur is None:
            if r > 2 * min_restarts:
                break
            continue
        while True:
            evals += 1
            move = _best_swap(prob, cur, sums, conflict)
            if move is None:
                break
            cur = move
            if time.perf_counter() > deadline:
                break
        key = prob.key(cur)
        if best is None or key < best_key:
            best, best_key = sorted(cur), key
        if best_key[0] <= ZERO and r >= 2:
            break
    return best, r, evals


def _random_feasible(prob, rng, conflict):
    """n distinct candidates pairwise at least the spacing apart: a random greedy pick, or (when the spacing is
    tight) greedily along the ring from a random start."""
    k, n = len(prob.vertices), prob.n
    if conflict is None:
        return [int(i) for i in rng.choice(k, n, replace=False)]
    for attempt in range(20):
        order = rng.permutation(k) if attempt < 10 else np.roll(np.arange(k), -int(rng.integers(k)))
        free = np.ones(k, bool)
        chosen = []
        for i in order:
            if free[i]:
                chosen.append(int(i))
                free &= ~conflict[i]
                free[i] = False
                if len(chosen) == n:
                    return chosen
    return None


def _best_swap(prob: Problem, cur: list, sums: _Sums | None, conflict):
    """The best single swap (one chosen candidate for one outside) that keeps the spacing, if it improves."""
    k = len(prob.vertices)
    inside = np.zeros(k, bool)
    inside[cur] = True
    outside = np.flatnonzero(~inside)
    if len(outside) == 0:
        return None
    blocked = None
    if conflict is not None:
        # an outside candidate conflicting with any chosen one other than the one it replaces
        cnt = conflict[np.ix_(outside, cur)]                      # |outside| x n
        blocked = (cnt.sum(axis=1)[None, :] - cnt.T) > 0           # n x |outside|
    if sums is not None:
        s = sums.p[cur].sum(axis=0)
        base = np.hypot(*(s - sums.target)) / sums.n
        # the new sum's distance to the target, for removing cur[a] and adding outside[b]
        new = s[None, None, :] - sums.p[cur][:, None, :] + sums.p[outside][None, :, :] - sums.target
        c = np.hypot(new[..., 0], new[..., 1]) / sums.n
        if blocked is not None:
            c[blocked] = np.inf
        a, b = np.unravel_index(np.argmin(c), c.shape)
        if c[a, b] < base - 1e-15:
            nxt = list(cur)
            nxt[a] = int(outside[b])
            return nxt
        return None
    base = prob.key(cur)
    best, best_key = None, base
    for a in range(len(cur)):
        for j, b in enumerate(outside):
            if blocked is not None and blocked[a, j]:
                continue
            nxt = list(cur)
            nxt[a] = int(b)
            key = prob.key(nxt)
            if key < best_key:
                best, best_key = nxt, key
    return best


def _convex_position(points: np.ndarray) -> bool:
    from shapely.geometry import MultiPoint
    hull = MultiPoint(points).convex_hull
    return hasattr(hull, "exterior") and len(hull.exterior.coords) - 1 == len(points)


def _hull_costs_triples(prob: Problem, sets: np.ndarray) -> np.ndarray:
    """The ``hull`` centroid cost of many triples at once: a triple's hull has all three as vertices unless they
    are collinear, when the middle one is not a vertex. (Checked against swarm_core.support in the tests.)"""
    p = prob.vertices[sets]                                        # m x 3 x 2
    a, b, c = p[:, 0], p[:, 1], p[:, 2]
    cross = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    scale = np.maximum(np.abs(p).max(axis=(1, 2)), 1e-12) ** 2
    centroid = p.mean(axis=1)
    col = np.abs(cross) <= 1e-12 * scale
    if col.any():
        q = p[col]
        d = np.hypot(*(q[:, :, None, :] - q[:, None, :, :]).transpose(3, 0, 1, 2))   # m' x 3 x 3
        i, j = np.unravel_index(d.reshape(len(q), -1).argmax(axis=1), (3, 3))
        centroid[col] = 0.5 * (q[np.arange(len(q)), i] + q[np.arange(len(q)), j])
    return np.hypot(*(centroid - prob.com).T)


def _exhaustive(prob: Problem, sets: np.ndarray, sums: _Sums | None) -> tuple[list, int]:
    if sums is None and prob.n == 3 and prob.objective == "com" and prob.centroid == "hull":
        if prob.min_spacing > 0:
            sets = sets[[prob.spacing_ok(s) for s in sets]]
        if len(sets) == 0:
            return None, 0
        c = _hull_costs_triples(prob, sets)
        ties = sets[c <= c.min() + ZERO][:2000]
        return min((list(map(int, s)) for s in ties), key=prob.key), len(sets)
    if sums is not None:
        sets = sets[_spacing_mask(sets, sums.dist, sums.s)]
        if len(sets) == 0:
            return None, 0
        c = sums.cost(sets)
        m = c.min()
        ties = sets[c <= m + ZERO][:2000]
    else:
        if prob.min_spacing > 0:
            sets = sets[[prob.spacing_ok(s) for s in sets]]
        if len(sets) == 0:
            return None, 0
        c = np.array([prob.cost(s) for s in sets])
        ties = sets[c <= c.min() + ZERO][:2000]
    best = min((list(map(int, s)) for s in ties), key=prob.key)
    return best, len(sets)


def _mitm(prob: Problem, sums: _Sums, incumbent: float, deadline: float) -> tuple[list | None, int, bool]:
    """Meet in the middle over the two halves of every set. -> (best set if better than ``incumbent``, nodes,
    completed: the search ran to its end, so the answer is proven)."""
    k, n = len(prob.vertices), prob.n
    big_r, small_r = (n + 1) // 2, n // 2
    if math.comb(k, big_r) > MITM_LIMIT:
        return None, 0, False
    if (math.comb(k, big_r) + math.comb(k, small_r)) * MITM_SECONDS_PER_SET > deadline - time.perf_counter():
        return None, 0, False
    big = _combos(k, big_r, MITM_LIMIT)
    small = _combos(k, small_r, MITM_LIMIT)
    big = big[_spacing_mask(big, sums.dist, sums.s)]
    small = small[_spacing_mask(small, sums.dist, sums.s)]
    if not len(big) or not len(small):
        return None, 0, True
    tree = cKDTree(sums.p[big].sum(axis=1))
    q = sums.target[None, :] - sums.p[small].sum(axis=1)
    best_val, best_set = incumbent * n + 1e-12, None
    pad = np.vstack([big, np.full((1, big_r), -1, big.dtype)])    # query() reports "no neighbour" as index len(big)
    rows = np.arange(len(small))
    kq = min(8, len(big))
    nodes = 0
    while len(rows):
        if time.perf_counter() > deadline:
            return best_set, nodes, False
        # only neighbours that could beat the best so far: the KD-tree prunes everything farther
        d, j = tree.query(q[rows], k=kq, distance_upper_bound=best_val)
        d = d.reshape(len(rows), -1)
        j = j.reshape(len(rows), -1)
        live = np.isfinite(d[:, 0])
        rows, d, j = rows[live], d[live], j[live]
        if not len(rows):
            break
        nodes += int(np.isfinite(d).sum())
        cand = pad[j]                                             # rows x kq x big_r
        aa = small[rows][:, None, :, None]                        # rows x 1 x small_r x 1
        valid = np.isfinite(d) & ~(aa == cand[:, :, None, :]).any(axis=(2, 3))
        if sums.dist is not None and small_r > 0:
            cross = sums.dist[aa[..., 0][..., None], cand[:, :, None, :]]   # rows x kq x small_r x big_r
            valid &= (cross >= sums.s - 1e-12).all(axis=(2, 3))
        dv = np.where(valid, d, np.inf)
        r_best = dv.min(axis=1)
        i = int(np.argmin(r_best))
        if r_best[i] < best_val:
            best_val = r_best[i]
            col = int(np.argmin(dv[i]))
            best_set = sorted(map(int, np.r_[small[rows[i]], cand[i, col]]))
        # rows whose kq nearest were all invalid but whose farther neighbours could still beat the best
        again = ~valid.any(axis=1) & np.isfinite(d[:, -1]) & (d[:, -1] < best_val) & (kq < len(big))
        rows = rows[again]
        kq = min(kq * 4, len(big))
    return best_set, nodes, True


def _branch_and_bound(prob: Problem, sums: _Sums, incumbent: list, deadline: float):
    """DFS over increasing indices with an 8-direction projection bound. Returns (best, lower bound, nodes)."""
    k, n = len(prob.vertices), prob.n
    ang = np.arange(8) * np.pi / 8
    U = np.c_[np.cos(ang), np.sin(ang)]
    Q = sums.p @ U.T                                              # k x 8
    T = sums.target @ U.T
    best = list(incumbent)
    best_val = float(sums.cost(np.array([best]))[0]) * n
    # suffix-sorted projections for fast bounds: for each start i and direction d, the running sums of sorted Q[i:, d]
    # (row m: the m smallest; row L - m subtracted from row L: the m largest)
    sorted_suffix = [np.vstack([np.zeros((1, len(ang))), np.cumsum(np.sort(Q[i:], axis=0), axis=0)])
                     for i in range(k + 1)]
    nodes = 0
    stack = [(0, (), np.zeros(2))]
    unexplored_lb = math.inf
    while stack:
        if time.perf_counter() > deadline:
            # the open nodes' bounds: the optimum is at least the smallest of them (and of the best value)
            unexplored_lb = min(unexplored_lb, _open_bound(sorted_suffix, U, T, stack, n))
            break
        i0, chosen, s = stack.pop()
        nodes += 1
        m = n - len(chosen)
        if m == 0:
            v = float(np.hypot(*(s - sums.target)))
            if v < best_val:
                best_val, best = v, list(chosen)
            continue
        if k - i0 < m:
            continue
        if _bound(sorted_suffix, U, T, s, i0, m) >= best_val - 1e-12:
            continue
        for i in range(k - m, i0 - 1, -1):   # push in reverse so the smallest index is explored first
            if sums.dist is not None and any(sums.dist[i, j] < sums.s - 1e-12 for j in chosen):
                continue
            stack.append((i + 1, chosen + (i,), s + sums.p[i]))
    lower = min(best_val, unexplored_lb) / n
    return best, lower, nodes


def _bound(sorted_suffix, U, T, s, i0, m) -> float:
    """Lower bound (times n) of the best completion of a partial set with sum ``s`` by ``m`` more vertices from
    index ``i0`` on: in each of the 8 directions, the target's projection minus the reachable range of sums."""
    cs = sorted_suffix[i0]
    length = len(cs) - 1
    if length < m:
        return math.inf
    lo, hi = cs[m], cs[length] - cs[length - m]
    need = T - s @ U.T
    gap = np.maximum(lo - need, 0) + np.maximum(need - hi, 0)
    return float(gap.max())


def _open_bound(sorted_suffix, U, T, stack, n) -> float:
    """The smallest :func:`_bound` over the open nodes ``stack`` [(i0, chosen, sum)], vectorised per start index
    (a deadline can leave thousands open: one call each overran the time limit by half a second)."""
    i0 = np.array([e[0] for e in stack])
    m = n - np.array([len(e[1]) for e in stack])
    need = T[None, :] - np.array([e[2] for e in stack]) @ U.T          # N x 8
    best = math.inf
    for start in np.unique(i0):
        rows = np.flatnonzero((i0 == start) & (m <= len(sorted_suffix[start]) - 1))
        if not len(rows):
            continue
        cs = sorted_suffix[start]
        length = len(cs) - 1
        lo, hi = cs[m[rows]], cs[length] - cs[length - m[rows]]
        gap = np.maximum(lo - need[rows], 0) + np.maximum(need[rows] - hi, 0)
        best = min(best, float(gap.max(axis=1).min()))
    return best


def exact(prob: Problem, opts: Options) -> ExactResult:
    t0 = time.perf_counter()
    deadline = t0 + opts.time_limit
    rng = np.random.default_rng(opts.seed)
    k, n = len(prob.vertices), prob.n
    # with every candidate a vertex of their convex hull (no three collinear), the hull of any subset has all of
    # the subset as vertices: the reference code's hull centroid is then the mean, and the problem a nearest sum
    summable = prob.objective == "com" and (prob.centroid == "points" or _convex_position(prob.vertices))
    sums = _Sums(prob) if summable else None
    vectorised = summable or (n == 3 and prob.objective == "com")

    def done(best, method, lower, nodes):
        cost = prob.cost(best)
        gap = max(0.0, cost - lower)
        return ExactResult(sorted(best), cost, gap if gap > ZERO else 0.0, nodes, method, time.perf_counter() - t0,
                           min(lower, cost))

    if prob.objective == "load" and prob.centroid == "points":
        # equal shares exactly when the support centroid is on the CoM: a zero com optimum is a zero load optimum
        com = exact(Problem(prob.vertices, prob.com, n, "com", "points", prob.min_spacing, prob.com_inside,
                            prob.grasp, prob.contacts, prob.fit), opts)
        if com.cost <= ZERO and com.gap <= ZERO:
            return done(com.indices, f"{com.method}, zero com error", 0.0, com.nodes)
    small = _combos(k, n, EXHAUSTIVE_LIMIT if vectorised else EXHAUSTIVE_LIMIT_SLOW)
    if small is not None:
        best, nodes = _exhaustive(prob, small, sums)
        if best is None:
            raise Infeasible(f"no placement of {n} robots keeps the minimum spacing of {prob.min_spacing} m")
        return done(best, "exhaustive", prob.cost(best), nodes)
    ls_sums = sums if sums is not None else (_Sums(prob) if prob.objective == "load" and prob.centroid == "points"
                                             else None)
    soft = t0 + min(SEARCH_SHARE * opts.time_limit, SEARCH_SECONDS)
    best, restarts, evals = _local_search(prob, rng, deadline, soft, ls_sums)
    if best is None:
        raise Infeasible(f"no placement of {n} robots keeps the minimum spacing of {prob.min_spacing} m "
                         f"was found in {restarts} random starts")
    cost = prob.cost(best)
    searched = f"local search, {restarts} restarts"
    if cost <= ZERO:
        return done(best, f"{searched}, reached 0", 0.0, evals)
    if sums is None:
        # no bound but 0 is known for these objectives
        return done(best, f"{searched}; no lower bound known but 0", 0.0, evals)
    found, nodes, complete = _mitm(prob, sums, cost, deadline)
    if found is not None and prob.cost(found) < cost - 1e-15:
        best, cost = found, prob.cost(found)
    if complete:
        return done(best, f"{searched}, then meet in the middle", cost, evals + nodes)
    best2, lower, bnodes = _branch_and_bound(prob, sums, best, deadline)
    if prob.cost(best2) < cost:
        best = best2
    proven = prob.cost(best) - lower <= ZERO
    return done(best, f"{searched}, then branch and bound" + ("" if proven else " (time limit: the bound is the "
                                                                                 "open branches' smallest)"),
                lower, evals + nodes + bnodes)
