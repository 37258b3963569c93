"""swarm_core: payload validation and the single implementation of the support metrics."""
import json

import numpy as np
import pytest

from swarm_core import footbot, support
from swarm_core.payload import PRESETS, PayloadError, load_payload_file, make_payload, preset


@pytest.mark.parametrize("name", PRESETS)
def test_presets_fit_ten_footbots(name):
    p = preset(name)
    assert p.polygon.is_valid and p.area > 0
    # the ring of robot centres touching the payload is long enough for 10 foot-bots side by side
    ring = p.polygon.buffer(footbot.RADIUS).exterior.length
    assert ring >= 10 * 2 * footbot.RADIUS * 1.3
    assert p.com_inside()


def test_non_convex_presets_are_non_convex():
    assert not preset("cross").is_convex and not preset("peanut").is_convex
    assert preset("circle").is_convex and preset("square").is_convex


@pytest.mark.parametrize("data, reason", [
    ({"vertices": [[0, 0], [1, 0]]}, "at least 3 vertices"),
    ({"vertices": [[0, 0], [1, 1], [1, 0], [0, 1]]}, "not a simple polygon"),
    ({"vertices": [[0, 0], [1, 0], [float("nan"), 1]]}, "not finite"),
    ({"vertices": [[0, 0], [1, 0], [2, 0]]}, "zero area"),
    ({"vertices": [[0, 0], [1, 0], [1, 1], [0, 1]], "com": [5, 5]}, "outside the outline"),
    ({"vertices": [[0, 0], [1, 0], [1, 1], [0, 1]], "com": [0.5]}, "com must be"),
    ({"vertices": "square"}, "pairs"),
    ({"outline": []}, "'vertices' list"),
])
def test_bad_payload_files_name_the_problem(tmp_path, data, reason):
    f = tmp_path / "p.json"
    f.write_text(json.dumps(data))
    with pytest.raises(PayloadError, match=reason):
        load_payload_file(f)


def test_yaml_payload_and_unreadable_files(tmp_path):
    f = tmp_path / "tri.yaml"
    f.write_text("name: tri\nvertices: [[0, 0], [1, 0], [0, 1]]\ncom: [0.3, 0.3]\n")
    p = load_payload_file(f)
    assert p.name == "tri" and np.allclose(p.com, [0.3, 0.3])
    bad = tmp_path / "bad.yaml"
    bad.write_text("vertices: [[0, 0], [1, 0]\n")
    with pytest.raises(PayloadError, match="not valid YAML"):
        load_payload_file(bad)
    with pytest.raises(PayloadError, match="cannot read"):
        load_payload_file(tmp_path / "missing.yaml")


def test_clockwise_outline_is_reoriented_and_com_defaults_to_centroid():
    p = make_payload([[0, 0], [0, 2], [2, 2], [2, 0]])
    assert p.polygon.exterior.is_ccw
    assert np.allclose(p.com, [1, 1])


def test_support_metrics_by_hand():
    pts = [[1, 0], [-1, 0], [0, 2]]
    com = [0, 0]
    assert np.allclose(support.support_centroid(pts), [0, 2 / 3])
    assert support.com_error(pts, com) == pytest.approx(2 / 3)
    assert support.is_viable(pts, com)
    # margin: distance from the origin to the triangle's nearest edge (the base y=0)
    assert support.stability_margin(pts, com) == pytest.approx(0.0)
    assert support.stability_margin(pts, [0, 0.5]) == pytest.approx(0.5)
    assert support.stability_margin(pts, [0, -1]) == pytest.approx(-1.0)
    assert not support.is_viable(pts, [0, -1])


def test_hull_variant_ignores_interior_points():
    pts = [[1, 1], [-1, 1], [-1, -1], [1, -1], [0.5, 0.5]]
    assert np.allclose(support.support_centroid(pts, "hull"), [0, 0])
    assert np.allclose(support.support_centroid(pts, "points"), [0.1, 0.1])


def test_load_shares_balance_force_and_moment():
    rng = np.random.default_rng(1)
    for _ in range(20):
        pts = rng.normal(size=(rng.integers(3, 9), 2))
        com = rng.normal(size=2) * 0.3
        f = support.load_shares(pts, com)
        assert f.sum() == pytest.approx(1.0)
        assert np.allclose(f @ pts, com)              # moment balance about the origin
        if support.com_error(pts, com) < 1e-12:
            assert np.allclose(f, 1 / len(pts))


def test_equal_shares_exactly_at_zero_com_error():
    pts = np.array([[1, 0], [-1, 0], [0, 1], [0, -1]], float)
    assert np.allclose(support.load_shares(pts, [0, 0]), 0.25)
    shares = support.load_shares(pts, [0.2, 0])
    assert support.load_spread(shares) > 0.1
    # unsupported CoM: some support would have to pull
    assert support.load_shares(pts, [2, 0]).min() < 0


def test_collinear_supports_least_squares():
    f = support.load_shares([[0, 0], [1, 0]], [0.25, 0])
    assert np.allclose(f, [0.75, 0.25])
    assert not support.is_viable([[0, 0], [1, 0]], [0.5, 0.0001])


def test_footbot_kinematics_round_trip():
    left, right = footbot.twist_to_wheels(0.1, 0.5)
    assert footbot.wheels_to_twist(left, right) == pytest.approx((0.1, 0.5))
    assert footbot.clamp_wheels(0.6, 0.3, 0.3) == pytest.approx((0.3, 0.15))
    assert footbot.proximity_reading(0.005) == 1.0
    d = 0.05
    assert footbot.proximity_distance(footbot.proximity_reading(d)) == pytest.approx(d)
    assert footbot.proximity_reading(0.05) == pytest.approx(0.0100527 / 0.050163144)


def _ring_supports(vertices, n, clearance, rng, count):
    """``count`` random supports of n robots on the ring ``clearance`` off the outline, 2R or more apart along it."""
    from shapely.geometry import Polygon
    ring = Polygon(vertices).buffer(footbot.RADIUS + clearance, join_style=1).exterior
    slack = ring.length - n * 2 * footbot.RADIUS
    for _ in range(count):
        gaps = rng.dirichlet(np.full(n, 0.3)) * slack
        s = (rng.uniform(0, ring.length) + np.cumsum(2 * footbot.RADIUS + gaps)) % ring.length
        yield np.array([ring.interpolate(x).coords[0] for x in s])


def _best_two_rows(vertices, com, n, ds=0.02):
    """The smallest CoM error of n robots touching the outline in two packed rows (2R apart along it; the free
    outline in two stretches), every start on a ``ds`` grid: how close real supports come to the bound."""
    from shapely.geometry import Polygon
    ring = Polygon(vertices).buffer(footbot.RADIUS, join_style=1).exterior
    length, step = ring.length, 2 * footbot.RADIUS
    s = np.arange(0.0, length, ds)
    pos = np.stack([[ring.interpolate((x + k * step) % length).coords[0] for x in s] for k in range(n)])
    sums = np.concatenate([np.zeros((1, len(s), 2)), np.cumsum(pos, axis=0)])    # sums[m, i]: m robots from s[i]
    apart = (s[None, :] - s[:, None]) % length                                    # start of row 2 after row 1
    best = np.inf
    for m in range(n // 2 + 1):
        e = np.hypot(*((sums[m][:, None, :] + sums[n - m][None, :, :]) / n - com).transpose(2, 0, 1))
        ok = (apart >= step * m - 1e-9) & (apart <= length - step * (n - m) + 1e-9)
        best = min(best, e[ok].min())
    return best


def test_com_reach_bounds_every_support_of_n_robots():
    """The L of examples/ (CoM off its area centroid): with 40 robots touching it no support balances it (the bound
    is > 0), none of many random supports beats the bound and the best of two packed rows comes within 5 mm of
    it; with 20 the CoM lies well inside (a margin)."""
    p = load_payload_file("examples/payloads/l_shape.yaml")
    reach = support.com_reach(p.vertices, p.com, 40, footbot.RADIUS)
    assert reach > 0.005
    rng = np.random.default_rng(0)
    errors = [support.com_error(s, p.com) for s in _ring_supports(p.vertices, 40, 0.0, rng, 300)]
    assert min(errors) >= reach - 1e-3
    assert reach - 1e-3 <= _best_two_rows(p.vertices, p.com, 40) < reach + 0.005   # and it is nearly reached
    assert support.com_reach(p.vertices, p.com, 20, footbot.RADIUS) < -0.1


def test_com_reach_of_a_centred_disc_and_of_a_far_com():
    circle = preset("circle")
    assert support.com_reach(circle.vertices, circle.com, 10, footbot.RADIUS) < -0.1
    # a CoM far outside: the bound is its distance to what the robots' centroid can reach, at most its distance
    # to the outline's ring
    far = np.asarray(circle.com) + [5.0, 0.0]
    reach = support.com_reach(circle.vertices, far, 10, footbot.RADIUS)
    assert 4.0 < reach < 5.0
    assert np.isnan(support.com_reach(circle.vertices, circle.com, 1000, footbot.RADIUS))   # they do not fit
