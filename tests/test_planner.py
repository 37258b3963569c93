"""oddrugs_planner core in the paper's abstract setting (robots on the listed vertices, ``grasp="vertices"``):
OddRuGS rules, the exact planner against brute force, request validation. The foot-bot grasp is in
test_planner_v2.py."""
import itertools
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oddrugs_planner import reference
from oddrugs_planner.exact import _hull_costs_triples
from oddrugs_planner.oddrugs import _neighbours_step, oddrugs
from oddrugs_planner.plan import plan as _plan
from oddrugs_planner.problem import make_problem
from swarm_core import support


def plan(*args, **kw):
    return _plan(*args, **{"grasp": "vertices", **kw})


def problem(vertices, com, n, **kw):
    return make_problem(vertices, com, n, **{"grasp": "vertices", **kw})


def test_oddrugs_moves_only_to_free_adjacent_vertices_and_never_revisits():
    prob, opts = problem(reference.circle(), (0, 0), 5, algorithm="oddrugs", max_steps=1000, seed=2)
    r = oddrugs(prob, opts)
    steps = r.path
    assert steps[0] == [0, 1, 2, 3, 4]
    k = len(prob.vertices)
    for a, b in zip(steps, steps[1:]):
        assert len(set(b)) == len(b)                                   # never two robots on a vertex
        for x, y in zip(a, b):
            assert (y - x) % k in (0, 1, k - 1)                          # stay or move to a neighbour
    assert len({frozenset(c) for c in steps}) == len(steps)            # no configuration revisited
    assert len(r.history) == len(steps) == r.steps + 1
    assert r.history == pytest.approx([support.com_error(prob.vertices[c], (0, 0)) for c in steps])
    first = next((i for i, c in enumerate(steps) if support.is_viable(prob.vertices[c], (0, 0))), -1)
    assert r.first_supported_step == first
    assert r.cost == pytest.approx(min(r.history))                      # the best seen, not the last
    assert r.cost == pytest.approx(support.com_error(prob.vertices[r.indices], (0, 0)))


def test_oddrugs_seeded_reproducible():
    a = plan(reference.box(), (0, 0), 5, "oddrugs", seed=7)
    b = plan(reference.box(), (0, 0), 5, "oddrugs", seed=7)
    c = plan(reference.box(), (0, 0), 5, "oddrugs", seed=8)
    assert a.indices == b.indices and a.cost_history == b.cost_history
    assert a.cost_history != c.cost_history


def test_oddrugs_runs_its_budget():
    r = plan(reference.circle(), (0, 0), 3, "oddrugs", seed=1)
    assert r.steps == 1000 and len(r.cost_history) == 1001 and r.gap != r.gap   # NaN: no bound


def test_oddrugs_terminates_when_boxed_in():
    # 4 robots on 5 vertices: few configurations exist (5), every one is soon visited
    sq = [[0, 0], [1, 0], [1.5, 0.5], [1, 1], [0, 1]]
    r = plan(sq, (0.5, 0.5), 4, "oddrugs", max_steps=1000, seed=0)
    assert r.success and r.steps < 10
    assert "every neighbour visited" in r.message


def test_neighbour_step_respects_occupancy():
    rng = np.random.default_rng(0)
    for _ in range(200):
        pos = [0, 1, 2]
        new = _neighbours_step(pos, 3, 0.0, rng, set(pos))
        assert sorted(new) == [0, 1, 2]          # full ring: nobody can move


def brute(vertices, com, n, objective="com", centroid="points", spacing=0.0):
    v = np.asarray(vertices, float)
    best = math.inf
    for s in itertools.combinations(range(len(v)), n):
        p = v[list(s)]
        if spacing > 0 and n > 1:
            d = np.hypot(*(p[:, None] - p[None]).transpose(2, 0, 1))[np.triu_indices(n, 1)]
            if d.min() < spacing - 1e-12:
                continue
        best = min(best, support.objective(p, com, objective, centroid))
    return best


polygons = st.integers(5, 11).flatmap(lambda k: st.tuples(
    st.just(k),
    st.lists(st.floats(0.3, 1.0), min_size=k, max_size=k),      # radii: star-shaped, often non-convex
    st.floats(-0.4, 0.4), st.floats(-0.4, 0.4),                 # off-centre CoM
    st.integers(1, 5), st.sampled_from(["com", "load"]), st.sampled_from(["points", "hull"]),
    st.sampled_from([0.0, 0.4])))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(polygons)
def test_exact_equals_brute_force(case):
    k, radii, cx, cy, n, objective, centroid, spacing = case
    a = np.arange(k) * 2 * np.pi / k
    v = np.c_[np.cos(a), np.sin(a)] * np.asarray(radii)[:, None]
    n = min(n, k)
    if objective == "load" and centroid == "hull":
        centroid = "points"
    truth = brute(v, (cx, cy), n, objective, centroid, spacing)
    r = plan(v, (cx, cy), n, "exact", objective, centroid=centroid, min_spacing=spacing)
    if not math.isfinite(truth):
        assert not r.success and "minimum spacing" in r.message
        return
    assert r.success, r.message
    assert r.gap == 0.0
    assert r.cost == pytest.approx(truth, abs=1e-9)


@pytest.mark.parametrize("n, optimum", [(3, 0.03733), (5, 0.00100), (10, 0.0), (20, 0.0)])
def test_exact_circle_optima(n, optimum):
    r = plan(reference.circle(), (0, 0), n, "exact")
    assert r.gap == 0.0 and r.cost == pytest.approx(optimum, abs=5e-6)


@pytest.mark.parametrize("n, optimum", [(3, 0.06083), (5, 0.03650), (10, 0.0)])
def test_exact_box_optima(n, optimum):
    r = plan(reference.box(), (0, 0), n, "exact")
    assert r.gap == 0.0 and r.cost == pytest.approx(optimum, abs=5e-6)
    # odd n on the box: every coordinate is an odd multiple of 4/31, so the mean is at least sqrt(2) (4/31) / n
    if n % 2:
        assert r.cost >= math.sqrt(2) * (4 / 31) / n - 1e-9


def test_exact_meet_in_the_middle_with_spacing_matches_local_reasoning():
    r = plan(reference.circle(), (0, 0), 5, "exact", min_spacing=1.0)
    assert r.success and r.gap == 0.0
    p = np.asarray(r.positions)
    d = np.hypot(*(p[:, None] - p[None]).transpose(2, 0, 1))[np.triu_indices(5, 1)]
    assert d.min() >= 1.0 - 1e-9


def test_exact_never_worse_than_oddrugs():
    for n in (3, 5):
        e = plan(reference.box(), (0, 0), n, "exact").cost
        for seed in range(3):
            assert e <= plan(reference.box(), (0, 0), n, "oddrugs", seed=seed).cost + 1e-12


def test_vectorised_hull_triples_agree_with_support():
    v = reference.box()
    sets = np.array([[0, 1, 2], [0, 10, 40], [5, 36, 70], [0, 31, 62]])
    prob, _ = problem(v, (0.1, 0.2), 3, centroid="hull")
    fast = _hull_costs_triples(prob, sets)
    slow = [support.com_error(v[s], (0.1, 0.2), "hull") for s in sets]
    assert np.allclose(fast, slow)


@pytest.mark.parametrize("kw, reason", [
    (dict(vertices=[[0, 0], [1, 0]], n=1), "at least 3 vertices"),
    (dict(vertices=[[0, 0], [1, 0], [float("nan"), 1]], n=1), "not finite"),
    (dict(vertices=[[0, 0], [1, 1], [1, 0], [0, 1]], n=2), "not a simple polygon"),
    (dict(n=5, vertices=[[0, 0], [1, 0], [0, 1]]), "more robots"),
    (dict(n=0), "at least 1"),
    (dict(n=2, algorithm="astar"), "unknown algorithm"),
    (dict(n=2, objective="speed"), "unknown objective"),
    (dict(n=2, centroid="area"), "unknown centroid"),
    (dict(n=2, max_steps=-1), "must not be negative"),
    (dict(n=2, max_steps=10**9), "step budget too large"),
    (dict(n=2, stay_probability=1.5), "stay probability"),
    (dict(n=2, initial_indices=[0, 0]), "distinct"),
    (dict(n=2, initial_indices=[0, 9]), "out of range"),
    (dict(n=2, com=(float("inf"), 0)), "CoM is not finite"),
    (dict(n=2, vertices=np.zeros((5000, 2))), "too many vertices"),
    (dict(n=2, time_limit=1e6), "time limit too large"),
])
def test_bad_requests_name_the_problem(kw, reason):
    v = kw.pop("vertices", [[0, 0], [1, 0], [1, 1], [0, 1]])
    com = kw.pop("com", (0.5, 0.5))
    n = kw.pop("n")
    alg = kw.pop("algorithm", "oddrugs")
    obj = kw.pop("objective", "com")
    r = plan(v, com, n, alg, obj, **kw)
    assert not r.success and reason in r.message, r.message


def test_com_outside_is_answered_but_unsupported():
    r = plan([[0, 0], [1, 0], [1, 1], [0, 1]], (3, 3), 3, "exact")
    assert r.success and not r.supported and "outside the payload" in r.message


def test_single_failure_by_hand():
    # a square of 4 at (±1, ±1), CoM at the origin: losing any corner leaves a triangle whose centroid is 1/3 of
    # the diagonal away, sqrt(2)/3; the CoM is then on that triangle's hypotenuse (margin 0)
    sq = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], float)
    e, m = support.single_failure(sq, (0, 0))
    assert e == pytest.approx(math.sqrt(2) / 3) and m == pytest.approx(0.0, abs=1e-12)
    assert support.objective(sq, (0, 0), "robust") == pytest.approx(math.sqrt(2) / 3)
    assert support.single_failure(sq[:1], (0, 0)) == (math.inf, -math.inf)


@pytest.mark.parametrize("k, n, seed", [(7, 3, 0), (8, 4, 1), (9, 4, 2), (10, 5, 3), (11, 3, 4)])
def test_robust_objective_equals_brute_force(k, n, seed):
    """The exact planner with objective robust (exhaustive here: a proof) against every subset by hand, and it is
    never worse after a loss than the com optimum."""
    rng = np.random.default_rng(seed)
    a = np.sort(rng.uniform(0, 2 * np.pi, k))
    v = np.c_[np.cos(a), np.sin(a)] * rng.uniform(0.4, 1.0, k)[:, None]
    com = tuple(rng.uniform(-0.2, 0.2, 2))
    truth = brute(v, com, n, "robust")
    r = plan(v, com, n, "exact", "robust", grasp="vertices")
    assert r.success and r.proven and r.cost == pytest.approx(truth, abs=1e-12)
    assert r.failure_com_error == pytest.approx(r.cost, abs=1e-12)
    com_plan = plan(v, com, n, "exact", "com", grasp="vertices")
    assert com_plan.failure_com_error >= r.failure_com_error - 1e-12


def test_robust_needs_two_robots():
    r = plan(reference.circle(), (0, 0), 1, "exact", "robust", grasp="vertices")
    assert not r.success and "at least 2 robots" in r.message
