"""Collective transport (issue #28), without DDS: the ground's friction against its analytic bound, the force
measurement against a known push, the goal beacon, the gripper, the transport's start and end, its metrics, the
launcher's goal options. The transport over DDS is in test_transport_graph.py."""
import math
from pathlib import Path

import numpy as np
import pytest

from swarm_bringup import launch
from swarm_core import footbot, transport
from swarm_core.payload import load_payload_file, make_payload, preset
from swarm_core.sensors import range_and_bearing as rab
from swarm_sim.config import GRAVITY, ConfigError, WorldConfig
from swarm_sim.world import World

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "payloads"
PLATE = dict(transport.TRANSPORT_PHYSICS)


def _pushed(payload, cfg, force, at=None, seconds=2.0):
    """A world whose payload is pushed by ``force`` (world frame, N) at the payload-frame point ``at`` (the CoM by
    default) for ``seconds``, no robot touching it. -> (world, CoM velocity, angular velocity)."""
    w = World(payload, ["fb0"], [(20.0, 20.0, 0.0)], cfg)
    at = tuple(payload.com) if at is None else at
    for _ in range(round(seconds / cfg.period)):
        for _ in range(cfg.substeps):      # (World.step resets nothing on the payload: a force per substep)
            w.payload_body.apply_force_at_world_point(tuple(force), w.payload_body.local_to_world(at))
            if w._plate is not None:
                w._plate_friction()
            w.space.step(cfg.period / cfg.substeps)
    return w, w.payload_body.velocity_at_local_point(tuple(payload.com)), w.payload_body.angular_velocity


@pytest.mark.parametrize("model", [{}, PLATE], ids=["joints", "plate"])
@pytest.mark.parametrize("name", ["cross", "offset_com"])
def test_the_payload_slides_exactly_above_its_coulomb_bound(model, name):
    """Through the CoM: 95 % of mu m g moves nothing; 120 % accelerates it at (F - mu m g) / m, the analytic
    value, in both ground models, on a preset and on a payload file with its CoM off its frame's origin."""
    payload = preset(name) if name != "offset_com" else load_payload_file(EXAMPLES / "offset_com.yaml")
    cfg = WorldConfig(**{"ground_friction": 0.3, **model})
    w = World(payload, ["fb0"], [(20.0, 20.0, 0.0)], cfg)
    bound = 0.3 * w.payload_mass * GRAVITY
    assert w.friction[0] == pytest.approx(bound)
    direction = np.array([math.cos(0.6), math.sin(0.6)])
    _, v, omega = _pushed(payload, cfg, 0.95 * bound * direction)
    assert math.hypot(*v) < 1e-9 and abs(omega) < 1e-9
    _, v, omega = _pushed(payload, cfg, 1.2 * bound * direction, seconds=2.0)
    expected = 0.2 * bound / w.payload_mass * 2.0
    assert np.allclose(v, expected * direction, rtol=1e-3, atol=1e-6) and abs(omega) < 1e-6


def test_a_sliding_plate_turns_under_a_torque_the_static_joints_hold():
    """The same push 5 cm off the CoM: the static model (a torque bound of its own) never turns the sliding
    payload; the plate (friction_points) does, since a sliding plate resists turning far less than a resting one."""
    payload = preset("square")
    turned = {}
    for label, model in (("joints", {}), ("plate", PLATE)):
        cfg = WorldConfig(**{"ground_friction": 0.3, **model})
        w = World(payload, ["fb0"], [(20.0, 20.0, 0.0)], cfg)
        w2, _, _ = _pushed(payload, cfg, (1.2 * w.friction[0], 0.0), at=(0.0, 0.05), seconds=1.0)
        turned[label] = abs(w2.payload_body.angle)
    assert turned["joints"] < 1e-9 and turned["plate"] > math.radians(5)


def _gripped_puller(mass=1.0, mu=0.5, speed=0.3):
    """A 0.3 m square of ``mass`` kg, one foot-bot touching its -x side facing away (-x), gripped, driving."""
    payload = make_payload([[-0.15, -0.15], [0.15, -0.15], [0.15, 0.15], [-0.15, 0.15]])
    cfg = WorldConfig(payload_mass=mass, ground_friction=mu, friction_points=25, goal_x=-5.0, goal_y=0.0)
    w = World(payload, ["fb0"], [(-0.15 - footbot.RADIUS - 0.005, 0.0, math.pi)], cfg)
    w.set_grip("fb0", True)
    assert w.gripped[0]
    for _ in range(30):                          # 3 s: past the start, sliding steadily
        w.step({"fb0": (speed, 0.0)})
    return w


def test_a_gripped_robot_pulling_a_sliding_payload_measures_its_friction():
    """Steady sliding: the one robot's force on the payload is the payload's Coulomb friction, mu m g."""
    w = _gripped_puller(mass=1.0, mu=0.5)
    assert w.payload_body.velocity.x < -0.05                      # it slides
    assert w.forces[0] == pytest.approx(0.5 * 1.0 * GRAVITY, rel=0.02)


def test_a_robot_pushing_a_payload_it_cannot_move_measures_its_motor_bound():
    """A contact push (no gripper) against a payload far heavier than one foot-bot: the drive saturates, so the
    contact force is the drive's bound, max_force (15 N), and the payload stays still."""
    payload = preset("square")
    cfg = WorldConfig(goal_x=5.0, goal_y=0.0)              # (a goal: the forces are measured)
    x = payload.polygon.bounds[0] - footbot.RADIUS - 0.01
    w = World(payload, ["fb0"], [(x, 0.0, 0.0)], cfg)
    for _ in range(20):
        w.step({"fb0": (0.1, 0.0)})
    assert w.forces[0] == pytest.approx(cfg.max_force, rel=1e-3)
    assert max(w.payload_drift()) < 1e-9


def test_a_gripper_shuts_only_within_reach_and_opens_again():
    payload = preset("square")
    x = payload.polygon.bounds[0] - footbot.RADIUS
    w = World(payload, ["near", "far"], [(x - 0.01, 0.0, 0.0), (x - 0.2, 1.0, 0.0)], WorldConfig())
    w.set_grip("near", True)
    w.set_grip("far", True)
    assert list(w.gripped) == [True, False] and w.transport_t == 0.0
    w.set_grip("near", False)
    assert not w.gripped.any() and w._parts[0][3].max_force == w.config.max_force


def test_the_goal_beacon_is_heard_from_everywhere_and_only_with_a_goal():
    names, poses = ["a", "b"], np.array([[0.0, 0.0, 0.0], [1.0, 0.0, math.pi / 2]])
    rng = np.random.default_rng(0)
    without = rab.readings(names, poses, [True, True], [b"", b""], (0.5, 0.0), rng, 3.0)
    assert all(r.sender != rab.GOAL for row in without for r in row)
    rows = rab.readings(names, poses, [True, True], [b"", b""], (0.5, 0.0), rng, 3.0, goal=(30.0, 40.0))
    goal = [next(r for r in row if r.sender == rab.GOAL) for row in rows]
    assert goal[0].range == pytest.approx(50.0) and goal[0].bearing == pytest.approx(math.atan2(40, 30))
    assert goal[1].bearing == pytest.approx(math.atan2(40, 29) - math.pi / 2)
    assert [[r for r in row if r.sender != rab.GOAL] for row in rows] == without   # the rest unchanged
    near = rab.readings(names, poses, [True, True], [b"", b""], (0.5, 0.0), rng, 3.0, goal=(30.0, 40.0),
                        goal_range=10.0)
    assert all(r.sender != rab.GOAL for row in near for r in row)
    # and on the wire: the encoder writes what the message would hold
    enc = rab.encode_many((1, 0), names, rab.rows(names, poses, [True, True], [b"S", b""], (0.5, 0.0), rng, 3.0,
                                                  goal=(30.0, 40.0)))
    assert [r.sender for r in rab.decode(enc[0])[1]] == ["b", rab.GOAL, rab.BEACON]


def test_the_goal_beacon_moves_on_along_the_waypoints():
    payload = preset("square")
    w = World(payload, ["fb0"], [(5.0, 5.0, 0.0)], WorldConfig(goal_x=0.05, goal_y=0.0), waypoints=[(2.0, 0.0)])
    assert w.goal == (0.05, 0.0)
    w.step({})
    assert w.goal == (2.0, 0.0) and w.goals == [(0.05, 0.0), (2.0, 0.0)]
    with pytest.raises(ConfigError):
        World(payload, ["fb0"], [(5.0, 5.0, 0.0)], WorldConfig(), waypoints=[(2.0, 0.0)])


def test_transport_metrics_of_a_known_way():
    """A CoM that goes straight to the goal in 10 ticks, turning 0.1 rad, pushed by two robots of 3 N and 1 N."""
    t = np.arange(12) * 0.1
    x = np.r_[0.0, np.linspace(0.0, 1.0, 11)]
    com = np.column_stack([x, np.zeros(12)])
    yaw = np.r_[0.0, np.linspace(0.0, 0.1, 11)]
    forces = np.tile([3.0, 1.0], (12, 1))
    gripped = np.ones((12, 2), bool)
    gripped[0] = False
    m = transport.metrics(t, com, yaw, forces, gripped, [(1.0, 0.0)], start_error=0.002)
    assert m["transport_start_s"] == 0.0 and m["goal_reached"] and m["time_to_goal_s"] == pytest.approx(1.0)
    assert m["path_error_max_m"] == 0.0 and m["travelled_m"] == pytest.approx(0.9)
    assert m["force_shares"] == {0: 0.75, 1: 0.25} and m["force_spread"] == pytest.approx(0.5)
    assert m["transport_start_com_error_m"] == 0.002
    assert transport.metrics(t, com, yaw, forces, np.zeros((12, 2), bool), [(1.0, 0.0)]) == \
        {"transport_start_s": None}
    assert transport.path_error([(1.0, 1.0), (2.0, 0.5)], (0, 0), [(2.0, 0.0), (2.0, 2.0)]).tolist() == \
        pytest.approx([1.0, 0.0])


@pytest.mark.parametrize("method", ["potential", "hybrid"])
def test_the_swarm_distributes_then_takes_the_payload_to_the_goal(method):
    """The closed loop without ROS: distribution, the decentralized start, every robot gripping, the payload's CoM
    within 10 cm of the goal, and a distributed swarm's payload barely turning (it would, pushed off its CoM)."""
    from swarm_agent.states import State
    from swarm_studies import offline
    pl = preset("peanut")
    cfg = WorldConfig(seed=1, publish_odom=True, goal_x=2.0, goal_y=-1.0, **PLATE)
    goals = offline.plan_goals(pl, 10, seed=1) if method == "hybrid" else None
    r = offline.run(pl, 10, 120, config=cfg, method=method, goals=goals, seed=1)
    s = offline.summary(r)
    assert s["goal_reached"] and s["final_goal_distance_m"] < transport.REACH, s
    assert s["robots_gripping"] == 10 and abs(s["rotation_deg"]) < 15, s
    assert not s["payload_moved"] and s["payload_drift_m"] < 0.01
    assert {State(x).name for x in r.states[-1]} == {"ARRIVED"}
    starts = {next(t for t, st in zip(r.t, r.states) if st[i] in (State.TRANSPORT, State.ARRIVED))
              for i in range(10)}
    assert max(starts) - min(starts) <= 0.5       # the start spreads through the swarm in a few ticks


def test_without_a_goal_nothing_changes():
    """No goal: no robot ever leaves its method's states for the transport's, and no force is measured."""
    from swarm_agent.states import State
    from swarm_studies import offline
    r = offline.run(preset("cross"), 6, 70, method="potential")
    assert not any(s in (State.TRANSPORT, State.ARRIVED) for row in r.states for s in row)
    assert "transport_start_s" not in offline.summary(r) and not r.world.forces.any()


def test_the_swarm_warns_when_it_cannot_move_the_payload():
    w = World(preset("circle"), ["fb0", "fb1"], [(3, 3, 0), (4, 4, 0)], WorldConfig(goal_x=1.0, goal_y=0.0))
    assert "cannot move this payload" in transport.too_weak(w) and "2 foot-bots x 15 N = 30 N" in transport.too_weak(w)
    assert transport.too_weak(World(preset("circle"), ["fb0"], [(3, 3, 0)], WorldConfig())) == ""


def test_goal_options_and_files(tmp_path):
    assert transport.parse_goal("3,1") == (3.0, 1.0) and transport.parse_goal(" -1.5, 2 ") == (-1.5, 2.0)
    for bad in ("3", "a,b", "1,2,3", "nan,1"):
        with pytest.raises(transport.GoalError):
            transport.parse_goal(bad)
    f = tmp_path / "way.yaml"
    f.write_text("waypoints: [[1, 0], [2.5, 1]]\n")
    assert transport.load_goal_file(f) == [(1.0, 0.0), (2.5, 1.0)]
    for text in ("[]", "[[1, 0], [2]]", "{a: 1}", "[[1, 0], ['x', 1]]", ": :"):
        f.write_text(text)
        with pytest.raises(transport.GoalError):
            transport.load_goal_file(f)
    p = transport.simulator_parameters([(1.0, 0.0), (2.5, 1.0)])
    assert p["goal_x"] == 1.0 and p["goal_waypoints"] == [2.5, 1.0] and p["ground_friction"] == 0.3


def test_the_launcher_refuses_a_bad_goal_in_one_line(tmp_path, capsys):
    assert launch.main(["-n", "3", "--goal", "3;1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--goal" in err[0] and "X,Y" in err[0], err
    assert launch.main(["-n", "3", "--goal-file", str(tmp_path / "none.yaml")]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_a_transport_run_is_longer_by_default_and_gives_the_simulator_its_goal():
    from swarm_bringup import composition
    from swarm_core import run
    o = launch.build_parser().parse_args(["-n", "3", "--goal", "3,1"])
    launch.validate(o)
    assert o.duration == composition.TRANSPORT_DURATION
    p = composition.parameters(o, run.robot_names(3), preset("cross"), np.zeros((3, 3)), None, False)
    assert (p["swarm_sim"]["goal_x"], p["swarm_sim"]["goal_y"]) == (3.0, 1.0)
    assert p["swarm_sim"]["ground_friction"] == 0.3 and p["swarm_sim"]["duration"] == 180.0
    o = launch.build_parser().parse_args(["-n", "3"])
    launch.validate(o)
    assert o.duration == composition.DURATION


def test_the_payload_follows_the_waypoints():
    """Two waypoints: the beacon shows the second once the CoM passed within 10 cm of the first; the payload ends
    at the second, its way close to the two straight legs."""
    from swarm_studies import offline
    pl = preset("cross")
    cfg = WorldConfig(seed=0, publish_odom=True, goal_x=1.5, goal_y=0.0, **PLATE)
    r = offline.run(pl, 10, 110, config=cfg, method="potential-refine", seed=0, params={"transport_start": 30.0},
                    waypoints=[(1.5, 1.5)])
    com = np.array(r.com)
    assert np.hypot(com[:, 0] - 1.5, com[:, 1]).min() <= transport.REACH
    s = offline.summary(r)
    assert s["goal"] == [1.5, 1.5] and s["waypoints"] == 2 and s["goal_reached"], s
    assert s["path_error_max_m"] < 0.15, s


def test_the_installed_parameter_files_leave_the_goal_to_the_launcher():
    """`--params sim` with `--goal`: the installed file must not put the goal (or the ground) back to its default."""
    from swarm_bringup.parameters import installed_texts
    sim = installed_texts()["sim.yaml"]
    for name in ("goal_x", "goal_y", "goal_waypoints", "ground_friction", "friction_points"):
        assert f"    # {name}:" in sim, name


def test_the_study_table_has_every_cell_and_reads_back_its_csv(tmp_path):
    """swarm-experiments --transport's table from its rows, and again from its csv (--report-only): every method
    and payload has a cell, a goal not reached counts as such (a csv holds 'False', which is truthy as text)."""
    import csv

    from swarm_studies import transport_study as T
    rows = []
    for k, (m, p, seed, fault) in enumerate(T.cases(2)):
        rows.append({"method": m, "payload": p, "seed": seed, "fault": fault, "goal_reached": k % 3 != 0,
                     "time_to_goal_s": 20.0, "transport_start_com_error_m": 0.002 * (1 + k % 5),
                     "rotation_deg_per_m": 1.0 + k % 4, "force_spread": 0.05, "robots_gripping": 10,
                     "payload_drift_m": 0.0, "distrusted": "-"})
    T.write_markdown(rows, tmp_path / "a.md", 2)
    with open(tmp_path / "transport.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=T.COLUMNS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    assert T.run(2, "local:1", tmp_path, report_only=True) == 0
    text = (tmp_path / "transport.md").read_text()
    assert text == (tmp_path / "a.md").read_text()
    table = [line for line in text.splitlines() if line.startswith("| ") and not line.startswith("| method")]
    assert len(table) == len(T.METHODS) + len(T.FAULT_METHODS) * (len(T.FAULTS))
    assert all("-" not in line.split("|")[2] for line in table[:len(T.METHODS)])
    n = sum(1 for r in rows if (r["method"], r["payload"], r["fault"]) == ("potential", "circle", "none"))
    reached = sum(r["goal_reached"] for r in rows if (r["method"], r["payload"], r["fault"]) ==
                  ("potential", "circle", "none"))
    assert f"| potential | {reached}/{n};" in text


def test_the_scene_draws_the_goal_and_the_way_so_far():
    from swarm_sim import scene
    m = scene.markers(["fb0"], np.zeros((1, 3)), [True], [False], preset("square").vertices, (0.0, 0.0),
                      {"fb0": "TRANSPORT"}, goal=(3.0, 1.0), path=[(0.0, 0.0), (0.5, 0.2)])
    by = {x.ns: x for x in m}
    assert (by["goal"].x, by["goal"].y) == (3.0, 1.0) and len(by["path"].points) == 2
    assert by["robots"].color == scene.STATE_COLORS["TRANSPORT"]
    from swarm_agent.states import State
    assert set(State.__members__) <= set(scene.STATE_COLORS)        # every state has its colour in the scene
    assert "goal" not in {x.ns for x in scene.markers(["fb0"], np.zeros((1, 3)), [True], [False],
                                                     preset("square").vertices, (0.0, 0.0))}


def test_no_rotation_per_metre_without_a_way():
    t = np.arange(5) * 0.1
    m = transport.metrics(t, np.zeros((5, 2)), np.r_[0, 0, 1e-6, 2e-6, 3e-6], np.ones((5, 2)), np.ones((5, 2), bool),
                          [(1.0, 0.0)])
    assert m["travelled_m"] == 0.0 and m["rotation_deg_per_m"] is None and not m["goal_reached"]
