"""What users bring, without DDS (issue #24): payload files with their CoM off the frame's origin, a payload file's
size kept, run-wide parameters refused when they contradict the run, the summary's flags."""
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from swarm_bringup import launch
from swarm_bringup.parameters import ParameterNameError, validate_file
from swarm_core import invariants, run
from swarm_core.payload import load_payload_file, make_payload
from swarm_core.usage import UsageError
from swarm_sim.world import World

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "payloads"
L_SHAPE = [[-1.05, -0.85], [0.15, -0.85], [0.15, 0.0], [-0.25, 0.0], [-0.25, 1.15], [-1.05, 1.15]]


def _rotated(vertices, com, angle, offset):
    c, s = math.cos(angle), math.sin(angle)
    r = np.array([[c, -s], [s, c]])
    return (np.asarray(vertices) @ r.T + offset).tolist(), (np.asarray(com) @ r.T + offset).tolist()


@pytest.mark.parametrize("angle,offset", [(0.0, (0.0, 0.0)), (0.7, (0.0, 0.0)), (2.0, (1.5, -0.8)),
                                          (-1.2, (-3.0, 2.0))])
def test_an_untouched_payload_with_an_off_origin_com_stays_still(angle, offset):
    """The L of the issue (CoM at (-0.45, -0.35) of its frame), rotated and offset frames: no robot touches it, so
    its pose and CoM do not change at all (it jumped by the CoM's offset on the first step)."""
    v, com = _rotated(L_SHAPE, [-0.45, -0.35], angle, offset)
    payload = make_payload(v, com, name="L")
    w = World(payload, ["fb0"], [[10.0, 10.0, 0.0]])
    pose0, com0 = w.payload_pose(), w.state().com
    for _ in range(20):
        w.step({})
    assert np.allclose(w.payload_pose(), pose0, atol=1e-9) and np.allclose(w.state().com, com0, atol=1e-9)
    assert w.payload_drift() == (pytest.approx(0.0, abs=1e-9), pytest.approx(0.0, abs=1e-9))


def test_payload_drift_is_measured_at_the_com():
    d, a = invariants.drift((0, 0, 0), (0, 0, math.pi / 2), (1.0, 0.0))   # turned about the frame's origin
    assert d == pytest.approx(math.sqrt(2)) and a == pytest.approx(math.pi / 2)
    assert invariants.drift_exceeded(d, 0.0) and not invariants.drift_exceeded(0.01, 0.01)


def test_live_com_error_counts_every_live_robot():
    """One robot of three away from the payload: the carriers' CoM error can be 0 while the live one is not."""
    w = World(make_payload([[-0.4, -0.4], [0.4, -0.4], [0.4, 0.4], [-0.4, 0.4]]), ["a", "b", "c"],
              [[-0.4 - 0.086, 0, 0], [0.4 + 0.086, 0, 0], [2.0, 0, 0]])
    g = w.state()
    assert list(g.contact) == [True, True, False] and g.com_error == pytest.approx(0.0, abs=1e-9)
    assert g.live_com_error == pytest.approx(2.0 / 3, abs=1e-6)


def _opts(*argv):
    return launch.build_parser().parse_args(list(argv))


def _write(tmp_path, name, data):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data))
    return str(p)


def test_a_payload_file_keeps_its_size(tmp_path):
    """A 0.2 m square fits 7 foot-bots: 10 are refused with that number (not silently scaled x2.5); --scale auto
    or --scale S scale it when asked; presets still scale by default."""
    f = _write(tmp_path, "small.yaml", {"vertices": [[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]})
    with pytest.raises(UsageError, match=r"only 7 foot-bots fit round the payload 'small'.*--scale"):
        launch.validate(_opts("--payload", f, "-n", "10"))
    o = _opts("--payload", f, "-n", "10", "--scale", "auto")
    launch.validate(o)
    assert o.scale_factor > 1
    o = _opts("--payload", f, "-n", "5")
    launch.validate(o)
    assert o.scale_factor == 1.0
    o = _opts("--shape", "cross", "-n", "30")
    launch.validate(o)
    assert o.scale_factor > 1


@pytest.mark.parametrize("section,params,option", [
    ("swarm_sim", {"tick_rate": 20.0}, "--tick-rate"),
    ("/**", {"tick_rate": 20.0}, "--tick-rate"),
    ("/**/agent", {"tick_rate": 5.0}, "--tick-rate"),
    ("swarm_sim", {"num_robots": 4}, "--robots"),
    ("swarm_sim", {"robot_prefix": "r"}, "fb0, fb1"),
    ("/**/agent", {"num_robots": 4}, "--robots"),
    ("swarm_sim", {"seed": 5}, "--seed"),
])
def test_a_run_wide_setting_in_a_parameter_file_is_refused_when_it_contradicts_the_run(tmp_path, section, params,
                                                                                       option):
    f = _write(tmp_path, "p.yaml", {section: {"ros__parameters": params}})
    with pytest.raises(ParameterNameError, match=f"run-wide.*{option}"):
        launch.validate(_opts("-n", "3", "--params", f))


def test_a_run_wide_setting_that_agrees_with_the_run_is_accepted(tmp_path):
    f = _write(tmp_path, "p.yaml", {"swarm_sim": {"ros__parameters": {"tick_rate": 20.0, "num_robots": 3}}})
    launch.validate(_opts("-n", "3", "--tick-rate", "20", "--params", f))
    validate_file(f)                                     # without the run's values: names only


def test_the_launcher_refuses_a_contradicting_tick_rate_in_one_line(tmp_path, capsys):
    f = _write(tmp_path, "p.yaml", {"swarm_sim": {"ros__parameters": {"tick_rate": 20.0}}})
    assert launch.main(["-n", "3", "--params", f]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "tick_rate" in err[0] and "--tick-rate" in err[0], err


def test_the_launcher_gives_the_run_wide_settings_to_every_node():
    from swarm_bringup import composition
    from swarm_core.payload import preset
    o = _opts("-n", "3", "--tick-rate", "20")
    launch.validate(o)
    p = composition.parameters(o, run.robot_names(3), preset("cross"), np.zeros((3, 3)), None, False)
    assert p["swarm_sim"]["tick_rate"] == 20.0 and p["/**/agent"]["tick_rate"] == 20.0
    assert p["swarm_sim"]["num_robots"] == 3 and p["/**/agent"]["num_robots"] == 3
    assert p["swarm_sim"]["robot_prefix"] == run.ROBOT_PREFIX


def test_the_launcher_warns_when_no_support_of_the_swarm_balances_the_payload():
    """80 robots round the L of examples/ at twice its size fill 80 of its ~107 places: however they stand, their
    centroid stays several cm from its CoM (support.com_reach), and the launcher says so in one line."""
    from swarm_core.payload import scaled
    l_shape = load_payload_file(EXAMPLES / "l_shape.yaml")
    line = launch.balance_warning(scaled(l_shape, 2.0), 80)
    assert line.startswith("warning: no support of 80 robots balances l_shape-x2")
    assert float(line.split("at least ")[1].split(" mm")[0]) > 50
    assert launch.balance_warning(l_shape, 20) is None and launch.balance_warning(scaled(l_shape, 2.5), 80) is None


def test_the_launcher_suggests_the_exact_planner_when_the_oddrugs_plan_is_far_off():
    """The L of examples/ with 20 robots: the launcher's OddRuGS plan is 17.2 cm off its CoM (the exact planner's
    is 0.01 mm: README, planner benchmark); its plan line says so. The peanut preset with 10 robots: OddRuGS is
    within 1 cm there, no hint."""
    from oddrugs_planner import plan as planner
    from oddrugs_planner import slots
    from swarm_core.payload import preset
    far = planner.plan(**slots.request_fields(load_payload_file(EXAMPLES / "l_shape.yaml"), 20, "oddrugs", 0))
    near = planner.plan(**slots.request_fields(preset("peanut"), 10, "oddrugs", 0))
    assert far.com_error > 0.05 and launch.plan_line(far).endswith("; --planner-algorithm exact may plan closer")
    assert near.com_error <= 0.01 and "--planner-algorithm" not in launch.plan_line(near)
