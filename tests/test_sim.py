"""swarm_sim core: sensors against hand-computed geometry, the foot-bot model, collisions, determinism, lockstep."""
import math
from pathlib import Path

import numpy as np
import pytest

from swarm_core import footbot
from swarm_core.payload import PRESETS, make_payload, preset
from swarm_sim import placement
from swarm_sim.config import WorldConfig
from swarm_sim.lockstep import Barrier, RecorderGate
from swarm_sim.world import World

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "payloads"

R = footbot.RADIUS
SQUARE = make_payload([[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]], name="sq")


def world_with(poses, payload=SQUARE, **cfg):
    names = [f"fb{i}" for i in range(len(poses))]
    return World(payload, names, poses, WorldConfig(**cfg))


def test_proximity_sees_a_payload_wall_at_a_known_distance():
    # robot facing -x, its rim 3 cm from the wall x = 0.5, so the rays pointing at the wall (behind it) see it
    d = 0.03
    w = world_with([[0.5 + R + d, 0.0, math.pi]])
    s = w.sense()
    ang = np.asarray(footbot.PROXIMITY_ANGLES)
    # ray i leaves the rim at angle a (base_link); the world direction is pi + a; the wall is towards -x (a near 0)
    for i, a in enumerate(ang):
        dirx = math.cos(math.pi + a)
        if dirx < -1e-9:
            # the rim point is at x0 = 0.5 + R + d + R cos(pi + a); distance along the ray to x = 0.5
            x0 = 0.5 + R + d + R * dirx
            t = (0.5 - x0) / dirx
            y = R * math.sin(math.pi + a) + t * math.sin(math.pi + a)
            if t <= footbot.PROXIMITY_RANGE and abs(y) <= 0.5:
                assert s.distances[0, i] == pytest.approx(t, abs=1e-9)
                expected = 1.0 if t < 0.009889556 else 0.0100527 / (t + 0.000163144)
                assert s.proximity[0, i] == pytest.approx(expected)
                continue
        assert s.proximity[0, i] == 0.0 and math.isinf(s.distances[0, i])
    # the two rays closest to the wall normal (angles +-pi/24) give the largest reading
    assert s.proximity[0, 0] == pytest.approx(s.proximity[0, 23]) == s.proximity[0].max()
    assert s.distances[0, 0] == pytest.approx(d / math.cos(math.pi / 24) + R * (1 / math.cos(math.pi / 24) - 1), abs=1e-6)


def test_proximity_sees_other_robots_and_reading_formula():
    gap = 0.02
    w = world_with([[2.0, 0.0, 0.0], [2.0 + 2 * R + gap, 0.0, 0.0]])
    s = w.sense()
    # robot 0's front rays (pi/24 and -pi/24 = ray 23) see robot 1
    assert 0 < s.distances[0, 0] < gap + 0.01
    assert s.distances[0, 0] == pytest.approx(s.distances[0, 23])
    assert s.proximity[0, 0] == pytest.approx(0.0100527 / (s.distances[0, 0] + 0.000163144))
    assert np.all(s.proximity[0, 6:18] == 0.0)           # nothing behind
    # robot 1 sees robot 0 behind it: rays 11 and 12 (pi -+ pi/24)
    assert s.proximity[1, 11] > 0 and s.proximity[1, 12] > 0
    assert s.proximity[1, 0] == 0.0


def test_rab_bearing_in_the_receiver_frame():
    # receiver at the origin facing +y; emitter at (1, 0): bearing -pi/2, range 1; beacon at the payload CoM
    w = world_with([[2.0, 2.0, math.pi / 2], [3.0, 2.0, math.pi]], payload=SQUARE)
    w.set_rab_data("fb1", b"\x01\x02")
    s = w.sense()
    r0 = {r.sender: r for r in s.rab[0]}
    assert r0["fb1"].range == pytest.approx(1.0)
    assert r0["fb1"].bearing == pytest.approx(-math.pi / 2)
    assert r0["fb1"].data == b"\x01\x02"
    assert r0["payload"].range == pytest.approx(math.hypot(2, 2))
    assert r0["payload"].bearing == pytest.approx(math.atan2(-2, -2) - math.pi / 2 + 2 * math.pi)
    r1 = {r.sender: r for r in s.rab[1]}
    assert r1["fb0"].bearing == pytest.approx(0.0, abs=1e-12)   # fb1 faces -x, fb0 is straight ahead


def test_rab_range_limit_occlusion_noise_and_drop():
    poses = [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [-1.0, 2.9, 0.0], [5.0, 5.0, 0.0]]
    w = world_with(poses)
    heard = {r.sender for r in w.sense().rab[0]}
    assert heard == {"fb1", "fb2", "payload"}              # fb3 is beyond 3 m
    w = world_with(poses, rab_occlusion=True)
    assert "fb1" not in {r.sender for r in w.sense().rab[0]}  # the square is between fb0 and fb1
    w = world_with(poses, rab_drop=1.0)
    assert {r.sender for r in w.sense().rab[0]} == {"payload"}
    a = world_with(poses, rab_range_noise=0.01, rab_bearing_noise=0.01, seed=3).sense().rab[0]
    b = world_with(poses, rab_range_noise=0.01, rab_bearing_noise=0.01, seed=3).sense().rab[0]
    assert [r.range for r in a] == [r.range for r in b]
    assert a[0].range != pytest.approx(2.0, abs=1e-9)


def test_failed_robot_stops_and_goes_silent():
    w = world_with([[2.0, 0.0, 0.0], [2.5, 0.0, 0.0]])
    w.set_failed("fb1")
    w.step({"fb1": (0.2, 0.0)})
    assert w.poses()[1, 0] == pytest.approx(2.5, abs=1e-6)
    assert "fb1" not in {r.sender for r in w.sense().rab[0]}


def test_equal_wheel_speeds_drive_straight_at_the_commanded_speed():
    w = world_with([[2.0, 1.0, 0.3]])
    v = 0.1
    for _ in range(10):                   # accelerate (bounded force)
        w.step({"fb0": (v, 0.0)})
    x0 = w.poses()[0].copy()
    for _ in range(50):
        w.step({"fb0": (v, 0.0)})
    x1 = w.poses()[0]
    travelled = np.hypot(*(x1[:2] - x0[:2]))
    assert travelled == pytest.approx(v * 5.0, rel=1e-3)
    assert math.atan2(x1[1] - x0[1], x1[0] - x0[0]) == pytest.approx(0.3, abs=1e-4)
    assert x1[2] == pytest.approx(0.3, abs=1e-4)


def test_wheel_speed_limit_and_turning():
    w = world_with([[2.0, 1.0, 0.0]], max_wheel_speed=0.2)
    for _ in range(30):
        w.step({"fb0": (1.0, 0.0)})
    b = w.bodies[0]
    assert math.hypot(*b.velocity) == pytest.approx(0.2, rel=1e-3)
    w = world_with([[2.0, 1.0, 0.0]])
    for _ in range(20):
        w.step({"fb0": (0.0, 1.0)})
    assert w.bodies[0].angular_velocity == pytest.approx(1.0, rel=1e-3)


def test_non_convex_payload_collides_inside_its_notch():
    cross = preset("cross")
    # a robot driving along -x into the concave corner between the +x arm and the +y arm is stopped by the arm
    # (x = 0.15 face of the +y arm), not by the hull of the cross
    w = World(cross, ["fb0"], [[0.45, 0.32, math.pi]])
    for _ in range(80):
        w.step({"fb0": (0.1, 0.0)})
    x, y, _ = w.poses()[0]
    assert x == pytest.approx(0.15 + R, abs=0.003)          # resting against the arm's face
    assert w.state().contact[0]
    assert cross.polygon.convex_hull.contains(cross.polygon.convex_hull.centroid)
    # and it is inside the convex hull of the cross: it entered the notch
    from shapely.geometry import Point
    assert cross.polygon.convex_hull.contains(Point(x, y))


def test_heavy_payload_barely_moves():
    """One foot-bot pushing at full drive does not move the payload (its ground friction is far above a foot-bot's
    force); the same push on a payload with almost no ground friction does, so the robot really pushed."""
    moved = {}
    for name, friction in (("heavy", float("nan")), ("light", 0.5)):
        w = world_with([[-0.5 - R - 0.001, 0.0, 0.0]], payload_friction_force=friction)
        for _ in range(50):
            w.step({"fb0": (0.3, 0.0)})
        assert w.rim_distances()[0] < 1e-3, name                # it drove into contact and pressed on
        moved[name] = np.hypot(*w.payload_pose()[:2])
    assert moved["heavy"] < 1e-3 and moved["light"] > 0.05, moved


def run_world(seed):
    p = preset("peanut")
    names = [f"fb{i}" for i in range(5)]
    w = World(p, names, placement.initial_poses(p, 5, "ring", seed), WorldConfig(seed=seed, rab_range_noise=0.01))
    rng = np.random.default_rng(seed)
    for _ in range(60):
        w.sense()
        w.step({n: (rng.uniform(-0.1, 0.2), rng.uniform(-1, 1)) for n in names})
    return w.poses(), w.payload_pose()


def test_deterministic_bit_identical():
    a, pa = run_world(4)
    b, pb = run_world(4)
    assert np.array_equal(a, b) and np.array_equal(pa, pb)
    c, _ = run_world(5)
    assert not np.array_equal(a, c)


def test_placements():
    p = preset("cross")
    cl = placement.initial_poses(p, 10, "cluster", 0)
    assert np.all(cl[:, 0] < p.polygon.bounds[0])          # all on the -x side
    ring = placement.initial_poses(p, 10, "ring", 1)
    from shapely.geometry import Point
    rims = [p.polygon.distance(Point(x, y)) - R for x, y, _ in ring]
    assert min(rims) >= 0.3 - 1e-9 and max(rims) <= 0.8 + 1e-9
    with pytest.raises(ValueError, match="unknown placement"):
        placement.initial_poses(p, 3, "spiral", 0)
    with pytest.raises(ValueError, match="overlapping the payload"):
        placement.initial_poses(p, 1, [[0, 0, 0]], 0)


def test_state_metrics_come_from_swarm_core():
    from swarm_core import support
    poses = [[0.5 + R + 0.005, 0, 0], [-0.5 - R - 0.005, 0, 0], [0, 0.5 + R + 0.005, 0], [3, 3, 0]]
    g = world_with(poses).state()
    assert list(g.contact) == [True, True, True, False]
    m = support.evaluate(np.asarray(poses)[:3, :2], [0, 0])
    assert g.com_error == pytest.approx(m.com_error)
    assert g.load_shares[3] == 0 and g.load_shares[:3].sum() == pytest.approx(1.0)


def test_barrier_waits_for_one_answer_per_robot_and_fails_the_silent():
    b = Barrier(["fb0", "fb1", "fb2"], timeout=1.0, startup_timeout=2.0, external={"fb2"})
    b.begin(0, now=0.0)
    assert b.answer("fb0", "act", 0, 0.1) and not b.answer("fb0", "act", 0, 0.1)   # duplicate ignored
    assert not b.answer("fb1", "act", 5, 0.1)                                      # wrong tick ignored
    assert not b.answer("fb1", "cmd", 0, 0.1)            # an agent's robot answers with its actuation, not cmd_vel
    assert not b.answer("fb2", "act", 0, 0.1)            # an external robot answers with cmd_vel
    assert b.waiting() == ["fb1", "fb2"] and not b.complete()
    assert b.answer("fb1", "act", 0, 0.2) and b.answer("fb2", "cmd", 0, 0.2)
    assert b.complete()
    b.begin(1, now=0.3)
    b.answer("fb0", "act", 1, 0.4)
    b.answer("fb2", "cmd", 1, 0.4)
    assert b.expire(1.0) == []
    failed = b.expire(1.4)
    assert [n for n, _ in failed] == ["fb1"] and "no answer to tick 1" in failed[0][1]
    assert b.complete() and b.live() == ["fb0", "fb2"]


def test_barrier_startup_timeout_for_agents_never_seen():
    b = Barrier(["fb0"], timeout=1.0, startup_timeout=3.0)
    b.begin(0, now=0.0)
    assert b.expire(2.0) == []
    (name, reason), = b.expire(3.5)
    assert "start-up timeout" in reason


def test_recorder_gate_holds_the_simulator_within_its_window_and_lets_go_of_a_silent_recorder():
    g = RecorderGate(window=100, timeout=30.0)
    assert not g.blocks(500, now=0.0)                   # no recorder has reported: nothing to wait for
    g.report(10, now=0.0)
    assert not g.blocks(110, now=0.0) and g.blocks(111, now=1.0)
    assert not g.expired(20.0)
    g.report(40, now=25.0)                              # a report during the wait restarts its silence clock
    assert not g.blocks(140, now=25.0) and g.blocks(141, now=26.0) and not g.expired(50.0)
    assert not g.blocks(140, now=27.0)                  # (a tick within the window ends the wait)
    assert g.blocks(200, now=30.0) and not g.blocks(40, now=30.0, window=0) and g.blocks(41, now=30.0, window=0)
    assert not g.expired(59.0) and g.expired(61.0)      # 30 s without a report while blocked: open for good
    assert "tick 40" in g.given_up and not g.blocks(10**6, now=62.0)
    g.report(300, now=63.0)
    assert not g.engaged                                # a late report does not close it again
    off = RecorderGate(window=0)                        # recorder_window 0: never waits
    off.report(0, now=0.0)
    assert not off.engaged and not off.blocks(10**6, now=0.0)


@pytest.mark.parametrize("shape", ["circle", "square", "cross", "peanut"])
def test_near_placement_is_the_papers_set_up(shape):
    """near: every robot a short distance (0.2-0.5 m, rim to payload) outside the payload, all round it, no two
    overlapping; the same seed gives the same poses."""
    import shapely
    p = preset(shape)
    poses = placement.initial_poses(p, 10, "near", seed=4)
    rim = shapely.distance(p.polygon, shapely.points(poses[:, :2])) - footbot.RADIUS
    assert np.all((rim >= 0.2 - 1e-9) & (rim <= 0.5 + 1e-9))
    d = np.hypot(*(poses[:, None, :2] - poses[None, :, :2]).transpose(2, 0, 1))[np.triu_indices(10, 1)]
    assert d.min() >= 2 * footbot.RADIUS
    ang = np.sort(np.arctan2(poses[:, 1] - p.com[1], poses[:, 0] - p.com[0]))
    assert np.diff(np.r_[ang, ang[0] + 2 * np.pi]).max() < np.pi          # all round it, not one side
    assert np.array_equal(poses, placement.initial_poses(p, 10, "near", seed=4))
    assert not np.array_equal(poses, placement.initial_poses(p, 10, "near", seed=5))
    with pytest.raises(placement.PlacementError, match="0 <= min <= max"):
        placement.initial_poses(p, 10, "near", seed=4, near_gap=(0.5, 0.2))


@pytest.mark.parametrize("shape, n, seed", [("circle", 3, 0), ("square", 5, 1), ("cross", 10, 2), ("peanut", 10, 3),
                                            ("l_shape", 20, 4)])
def test_around_placement_puts_one_robot_in_each_sector(shape, n, seed):
    """around (the paper's Fig. 2): robot k's bearing from the outline's centroid lies in the middle half of the
    k-th sector of 360/n degrees (the sectors turned by one random offset), its rim 0.2-0.5 m from the payload, no two
    overlapping; on presets and on a user's L-shaped file alike."""
    import shapely

    from swarm_core.payload import load_payload_file
    p = preset(shape) if shape in PRESETS else load_payload_file(EXAMPLES / f"{shape}.yaml")
    poses = placement.initial_poses(p, n, "around", seed)
    rim = shapely.distance(p.polygon, shapely.points(poses[:, :2])) - footbot.RADIUS
    assert np.all((rim >= 0.2 - 1e-6) & (rim <= 0.5 + 1e-6)), rim
    d = np.hypot(*(poses[:, None, :2] - poses[None, :, :2]).transpose(2, 0, 1))[np.triu_indices(n, 1)]
    assert d.min() >= 2 * footbot.RADIUS + 0.02 - 1e-9
    c = p.centroid
    ang = np.arctan2(poses[:, 1] - c[1], poses[:, 0] - c[0])
    width = 2 * np.pi / n
    # each within a quarter sector of its sector's middle, so robot k lies k sectors on from robot 0, give or take half
    rel = np.remainder(ang - ang[0], 2 * np.pi)
    assert np.all(np.abs(rel - np.arange(n) * width) <= width / 2 + 1e-6), np.degrees(rel)
    assert np.array_equal(poses, placement.initial_poses(p, n, "around", seed))


def test_around_placement_refuses_more_robots_than_fit_round_the_payload():
    with pytest.raises(placement.PlacementError, match="one per sector"):
        placement.initial_poses(preset("circle"), 60, "around", 0)
