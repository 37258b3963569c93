"""swarm_studies.equilibria: the potential is the controller's Eq. 1, and its settled states on the presets."""
import math

import numpy as np
import pytest

from swarm_agent.controller import BEACON, Reading, repulsion
from swarm_core.payload import preset
from swarm_studies import equilibria


def test_minus_gradient_of_the_potential_is_the_controllers_eq1():
    """The analysis is about the force the agents apply: -grad U equals controller.repulsion() rotated to the world."""
    rng = np.random.default_rng(3)
    pts = np.array([[0.0, 0.0], [0.7, 0.1], [-0.2, 0.9], [0.5, -0.8]])
    com = np.array([0.1, 0.2])
    a, b = 1.3, 0.4
    _, f = equilibria.potential_and_forces(pts, com, a, b)
    for i, p in enumerate(pts):
        yaw = rng.uniform(-math.pi, math.pi)
        rab = []
        for j, q in enumerate(list(pts) + [com]):
            if j == i:
                continue
            rel = q - p
            rab.append(Reading(BEACON if j == len(pts) else f"fb{j}", float(np.hypot(*rel)),
                               math.atan2(rel[1], rel[0]) - yaw))
        fx, fy = repulsion(rab, a, b)
        world = (fx * math.cos(yaw) - fy * math.sin(yaw), fx * math.sin(yaw) + fy * math.cos(yaw))
        assert world == pytest.approx(tuple(f[i]), rel=1e-9)


def test_gradient_matches_finite_differences():
    curve = equilibria.ContactCurve(preset("cross"))
    s = np.array([0.2, 1.1, 2.3, 3.0])
    u0, g = equilibria._energy(s, curve, 1.0, 0.1)
    h = 1e-6
    for k in range(len(s)):
        e = np.zeros_like(s)
        e[k] = h
        num = (equilibria._energy(s + e, curve, 1.0, 0.1)[0] - equilibria._energy(s - e, curve, 1.0, 0.1)[0]) / (2 * h)
        assert g[k] == pytest.approx(num, rel=1e-4, abs=1e-6)


def test_three_robots_settle_spread_out_on_the_circle():
    curve = equilibria.ContactCurve(preset("circle"))
    states = equilibria.settled_states(curve, 3, 0.1, 8, np.random.default_rng(0))
    for st in states:
        d = np.linalg.norm(st.points[:, None] - st.points[None], axis=-1)[np.triu_indices(3, 1)]
        assert d.min() > 0.95 * d.max()        # (nearly) equilateral
        assert st.com_error < 0.01


def test_three_robots_on_the_square_always_settle_far_off():
    """The structural limit of Eq. 1 the README reports: on the square every settled state of three robots puts
    them in three of the four corners, about 19 cm off, for b = 0 and for b/a = 0.1."""
    curve = equilibria.ContactCurve(preset("square"))
    for ratio in (0.0, 0.1):
        states = equilibria.settled_states(curve, 3, ratio, 8, np.random.default_rng(1))
        assert min(st.com_error for st in states) > 0.10
        for st in states:                          # every robot at a corner (the outline's half-width is 0.4 m)
            assert np.abs(st.points).min(axis=1).min() > 0.38


def test_cli_table_and_bad_arguments(tmp_path, capsys):
    out = tmp_path / "eq.md"
    assert equilibria.main(["--presets", "circle", "--robots", "3", "--ratios", "0", "--starts", "2",
                            "--out", str(out), "--plot", str(tmp_path / "eq.png")]) == 0
    assert (tmp_path / "eq.png").read_bytes()[:4] == b"\x89PNG"
    text = out.read_text()
    assert "| circle | 3 | 0 |" in text and "swarm-equilibria" in text
    with pytest.raises(SystemExit) as e:
        equilibria.main(["--robots", "1"])
    assert e.value.code == 2
    assert "--robots must be >= 2" in capsys.readouterr().err


def test_closest_to_balance_within_the_criterion():
    """On the circle a balanced, stable state lies within 3 cm; on the square (3 robots) nothing within 3 cm is
    near balance (a robot still feels far more than the controller's dead band) and it does not stay there."""
    rng = np.random.default_rng(2)
    circle = equilibria.closest_to_balance(equilibria.ContactCurve(preset("circle")), 3, 0.0, 0.03, 6, rng)
    assert circle.force < 1e-3 and circle.com_error <= 0.03 and circle.stable
    square = equilibria.closest_to_balance(equilibria.ContactCurve(preset("square")), 3, 0.0, 0.03, 6, rng)
    assert square.force > 0.3 and not square.stable
