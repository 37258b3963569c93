"""Planner v2: executable foot-bot plans on any payload, an exact planner that is never worse than a good heuristic
and honest about its bound, its time limit, and OddRuGS's move rule as the paper states it."""
import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

from oddrugs_planner import grasp
from oddrugs_planner.oddrugs import _neighbours_step
from oddrugs_planner.plan import plan
from swarm_core import footbot, support
from swarm_core.payload import make_payload

R, C = grasp.DEFAULT_RADIUS, grasp.DEFAULT_CLEARANCE


def star(k, radii, scale=1.0, seed=None):
    a = np.arange(k) * 2 * np.pi / k
    return np.c_[np.cos(a), np.sin(a)] * np.asarray(radii)[:, None] * scale


def check_executable(r, outline, radius=R, clearance=C):
    """Centres 2R + c apart, on the grown outline (within 1 mm), discs touching and not overlapping the payload."""
    poly = Polygon(outline)
    p = np.asarray(r.positions)
    if len(p) > 1:
        d = np.hypot(*(p[:, None] - p[None]).transpose(2, 0, 1))[np.triu_indices(len(p), 1)]
        assert d.min() >= 2 * radius + clearance - 1e-9
    to_payload = shapely.distance(poly, shapely.points(p))
    assert np.all(to_payload >= radius - 1e-9), "a robot disc overlaps the payload"
    assert np.all(np.abs(to_payload - (radius + clearance)) <= 1e-3), "a robot is not on the grown outline"
    cp = np.asarray(r.contacts)
    assert len(cp) == len(p)
    assert np.all(shapely.distance(poly.exterior, shapely.points(cp)) <= 1e-9)        # on the payload's outline
    assert np.allclose(np.hypot(*(p - cp).T), to_payload, atol=1e-9)                  # the nearest payload point


polygons = st.integers(5, 12).flatmap(lambda k: st.tuples(
    st.just(k), st.lists(st.floats(0.35, 1.0), min_size=k, max_size=k), st.floats(0.3, 1.5),
    st.floats(-0.2, 0.2), st.floats(-0.2, 0.2), st.integers(1, 14), st.sampled_from(["oddrugs", "exact"])))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(polygons)
def test_footbot_plans_are_executable_on_random_polygons(case):
    k, radii, scale, cx, cy, n, algorithm = case
    v = star(k, radii, scale)
    com = (cx * scale, cy * scale)
    r = plan(v, com, n, algorithm, time_limit=0.5)
    if not r.success:
        assert "do not fit" in r.message and f"{r.max_robots} fit" in r.message, r.message
        assert n > r.max_robots
        return
    check_executable(r, v)
    assert r.max_robots >= n and r.grasp == "footbot"


def test_footbot_plan_on_non_convex_inner_corners():
    """The cross's inner corners: no robot may stand in them (the grown outline rounds them)."""
    from swarm_core.payload import preset
    p = preset("cross")
    for n in (3, 5, 10, 20):
        r = plan(p.vertices, p.com, n, "exact", time_limit=2.0)
        assert r.success, r.message
        check_executable(r, p.vertices)


def test_too_many_robots_says_how_many_fit():
    from swarm_core.payload import preset
    p = preset("circle")
    r = plan(p.vertices, p.com, 40, "oddrugs")
    assert not r.success and "do not fit" in r.message
    fit = r.max_robots
    ring = 2 * math.pi * (0.5 + R + C)
    assert fit <= ring / (2 * R + C) + 1e-9                  # no more than the perimeter allows
    ok = plan(p.vertices, p.com, fit, "oddrugs")
    assert ok.success, ok.message                            # and that many can indeed be placed
    check_executable(ok, p.vertices)


def test_service_defaults_are_the_planners():
    from swarm_msgs.srv import PlanGrasp
    req = PlanGrasp.Request()
    assert req.grasp == "footbot" and req.robot_radius == footbot.RADIUS == R and req.clearance == C


# ---- the exact planner against a plain heuristic --------------------------------------------------------------------
def plain_local_search(v, com, n, restarts, seed, spacing=0.0):
    """50 restarts of a textbook first-improvement one-swap local search (independent of the planner's code)."""
    rng = np.random.default_rng(seed)
    k = len(v)
    target = n * np.asarray(com)
    d = np.hypot(*(v[:, None] - v[None]).transpose(2, 0, 1)) if spacing > 0 else None
    best = math.inf
    for _ in range(restarts):
        for _try in range(100):
            cur = list(rng.choice(k, n, replace=False))
            if d is None or all(d[a, b] >= spacing - 1e-12 for i, a in enumerate(cur) for b in cur[i + 1:]):
                break
        else:
            continue
        s = v[cur].sum(axis=0)
        improved = True
        while improved:
            improved = False
            for i in range(n):
                rest = cur[:i] + cur[i + 1:]
                out = np.setdiff1d(np.arange(k), cur)
                if d is not None:
                    out = out[(d[np.ix_(out, rest)] >= spacing - 1e-12).all(axis=1)]
                new = s - v[cur[i]] + v[out]
                c = np.hypot(*(new - target).T)
                better = np.flatnonzero(c < np.hypot(*(s - target)) - 1e-15)
                if len(better):
                    j = int(out[better[0]])
                    s = s - v[cur[i]] + v[j]
                    cur[i] = j
                    improved = True
        best = min(best, float(np.hypot(*(s - target)) / n))
    return best


def hexagon(jitter=0.0, seed=0):
    rng = np.random.default_rng(seed)
    a = np.arange(6) * np.pi / 3
    r = 1.3 * (1 + jitter * rng.uniform(-1, 1, 6))
    return np.c_[r * np.cos(a), r * np.sin(a)]


L_SHAPE = np.array([[0, 0], [1.2, 0], [1.2, 0.4], [0.4, 0.4], [0.4, 1.0], [0, 1.0]])


@pytest.mark.parametrize("outline, com, spacing, n", [
    (hexagon(), (0.11, -0.07), 0.05, 20),        # the case: 156 candidates
    (hexagon(0.15, 3), (0.2, 0.05), 0.04, 10),   # jittered, about 200 candidates
    (L_SHAPE, (0.35, 0.3), 0.02, 7),             # non-convex, 240 candidates
    (hexagon(0.1, 5), (-0.1, 0.12), 0.03, 15),   # about 270 candidates
])
def test_exact_is_never_worse_than_fifty_restarts_of_a_plain_local_search(outline, com, spacing, n):
    v = make_payload(outline, com).outline_points(spacing)
    assert 100 <= len(v) <= 300
    # 6 s, not 2: within 2 s a machine three times slower (seen) makes ~90 restarts and the jittered hexagon's
    # answer is 2 % worse than the plain search's 50; with 6 s it is better on that machine too
    r = plan(v, com, n, "exact", grasp="vertices", time_limit=6.0)
    heuristic = plain_local_search(v, com, n, 50, seed=1)
    assert r.success and r.cost <= heuristic + 1e-12, (r.cost, heuristic, r.message)
    assert r.lower_bound <= r.cost and r.gap == pytest.approx(r.cost - r.lower_bound)


def test_exact_with_foot_bot_spacing_is_never_worse_than_the_plain_search():
    outline, com = hexagon(0.1, 2), (0.15, -0.1)
    r = plan(outline, com, 12, "exact", time_limit=2.0)
    v = grasp.candidates(outline, R, C)[0]
    heuristic = plain_local_search(v, com, 12, 50, seed=2, spacing=2 * R + C)
    assert r.success and r.cost <= heuristic + 1e-12, (r.cost, heuristic)


@pytest.mark.parametrize("n", [3, 4, 5])
def test_exact_proves_small_swarms_on_200_candidates_within_10_s(n):
    outline, com = hexagon(0.15, 7), (0.13, -0.08)
    v = make_payload(outline, com).outline_points(make_payload(outline, com).polygon.length / 200)
    assert len(v) == 200
    r = plan(v, com, n, "exact", grasp="vertices", time_limit=10.0)
    assert r.success and r.proven and r.gap == 0.0, r.message
    assert r.solve_time_s <= 10.0 * 1.1 + 0.05
    assert r.cost <= plain_local_search(v, com, n, 20, seed=0) + 1e-12


def test_exact_proof_is_checked_by_brute_force_on_a_small_ring():
    import itertools
    outline, com = hexagon(0.2, 11), (0.05, 0.1)
    v = make_payload(outline, com).outline_points(make_payload(outline, com).polygon.length / 40)
    r = plan(v, com, 4, "exact", grasp="vertices", time_limit=5.0)
    truth = min(support.com_error(v[list(s)], com) for s in itertools.combinations(range(len(v)), 4))
    assert r.proven and r.cost == pytest.approx(truth, abs=1e-12)


@pytest.mark.parametrize("algorithm", ["exact", "oddrugs"])
def test_time_limit_is_respected(algorithm):
    v = make_payload(hexagon(), (0.11, -0.07)).outline_points(0.05)
    limit = 1.0
    r = plan(v, (0.11, -0.07), 20, algorithm, grasp="vertices", time_limit=limit, max_steps=1_000_000)
    assert r.success
    assert r.solve_time_s <= 1.1 * limit + 0.05, r.solve_time_s
    if algorithm == "exact" and not r.proven:
        assert "not proven" in r.message and r.gap > 0


def test_unproven_answers_say_so_and_bound_honestly():
    v = make_payload(hexagon(), (0.11, -0.07)).outline_points(0.05)
    r = plan(v, (0.11, -0.07), 10, "exact", grasp="vertices", time_limit=0.5)
    assert r.success
    if r.proven:
        assert r.gap == 0.0 and r.lower_bound == pytest.approx(r.cost)
    else:
        assert 0.0 <= r.lower_bound < r.cost and r.gap == pytest.approx(r.cost - r.lower_bound)


# ---- OddRuGS's move rule ------------------------------------------------------------------------------------------
def stay_frequency(pos, occupied, k=100, stay=0.2, draws=20000, seed=0):
    rng = np.random.default_rng(seed)
    return sum(_neighbours_step(pos, k, stay, rng, set(occupied))[0] == pos[0] for _ in range(draws)) / draws


def test_a_robot_with_one_occupied_neighbour_stays_with_probability_0_2():
    # robot 0 (moved first) at vertex 5, another robot on vertex 6: it has one free neighbour
    f = stay_frequency([5, 6], {5, 6})
    assert abs(f - 0.2) < 0.01, f


def test_a_free_robot_stays_with_0_2_and_moves_either_way_evenly():
    rng = np.random.default_rng(1)
    moves = [_neighbours_step([50], 100, 0.2, rng, {50})[0] - 50 for _ in range(20000)]
    assert abs(moves.count(0) / 20000 - 0.2) < 0.01
    assert abs(moves.count(1) / 20000 - 0.4) < 0.012 and abs(moves.count(-1) / 20000 - 0.4) < 0.012


def test_a_boxed_in_robot_stays():
    assert stay_frequency([5, 4, 6], {4, 5, 6}, draws=2000) == 1.0


def test_the_launchers_request_plans_slots_2_mm_off_and_2r_plus_1_cm_apart():
    """The planned methods' request (one code path with the service): slots a goto controller can hold."""
    from oddrugs_planner import slots
    from swarm_core.payload import preset
    p = preset("square")
    f = slots.request_fields(p, 10, "oddrugs", 0)
    kw = {k: f[k] for k in ("seed", "time_limit", "grasp", "robot_radius", "clearance", "min_spacing")}
    r = plan(f["vertices"], f["com"], 10, f["algorithm"], **kw)
    assert r.success, r.message
    check_executable(r, p.vertices, clearance=slots.CLEARANCE)
    q = np.asarray(r.positions)
    assert np.hypot(*(q[:, None] - q[None]).transpose(2, 0, 1))[np.triu_indices(10, 1)].min() >= 2 * R + 0.01 - 1e-9


@pytest.mark.parametrize("file, scale, n", [("l_shape.yaml", 1.25, 40), ("offset_com.yaml", 2.5, 80)])
def test_the_exact_planner_balances_a_swarm_that_fills_most_of_a_user_payloads_outline(file, scale, n):
    """Issue #24, item 7: the launcher's request for a tight swarm (n of the 42 and 102 robots that fit on the
    default candidates) on the example payload files. On those candidates every robot took 3 or 5 candidate steps of
    room and the exact planner's plan stayed 280 and 294 mm off a CoM that com_reach shows reachable; on the fine
    candidates of a tight swarm it is within a millimetre."""
    from pathlib import Path

    from oddrugs_planner import slots
    from swarm_core.payload import load_payload_file, scaled
    payload = scaled(load_payload_file(Path(__file__).resolve().parents[1] / "examples" / "payloads" / file), scale)
    assert support.com_reach(payload.vertices, payload.com, n, footbot.RADIUS, footbot.CONTACT_TOLERANCE) < -0.1
    f = slots.request_fields(payload, n, "exact", 0)
    f["time_limit"] = 2.0
    r = plan(**f)
    assert r.success, r.message
    check_executable(r, payload.vertices, clearance=slots.CLEARANCE)
    assert np.hypot(*(np.asarray(r.positions)[:, None] - np.asarray(r.positions)[None]).transpose(2, 0, 1))[
        np.triu_indices(n, 1)].min() >= slots.SLOT_SPACING - 1e-9
    assert r.com_error <= 0.001, (r.com_error, r.message)
