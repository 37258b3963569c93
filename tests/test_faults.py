"""swarm_sim.faults and their effect on the world (pure: no ROS)."""
import math

import numpy as np
import pytest

from swarm_agent.states import State
from swarm_core import footbot
from swarm_core.payload import preset
from swarm_sim import faults
from swarm_sim.config import WorldConfig
from swarm_sim.lockstep import Barrier
from swarm_sim.world import World

NAMES = ["fb0", "fb1", "fb2"]


def touching_world(absent=()):
    """Three robots touching a square's sides (rims 5 mm off), facing it."""
    p = preset("square")
    h = p.vertices[:, 0].max()
    r = h + footbot.RADIUS + 0.005
    poses = [[r, 0.0, np.pi], [-r, 0.0, 0.0], [0.0, r, -np.pi / 2]]
    return World(p, NAMES, poses, WorldConfig(seed=0), absent=absent)


def heard_by(world, i):
    return {r.sender for r in world.sense().readings["rab"][i]}


@pytest.mark.parametrize("spec, want", [
    ("fb1:stop@20", faults.Fault("fb1", "stop", 20.0)),
    ("fb2:remove@0", faults.Fault("fb2", "remove", 0.0)),
    ("fb0:sensor=rab/drop@15.5", faults.Fault("fb0", "sensor", 15.5, "rab", "drop")),
    ("fb1:join=0.8,0,3.14@20", faults.Fault("fb1", "join", 20.0, pose=(0.8, 0.0, 3.14))),
])
def test_specifications(spec, want):
    assert faults.parse(spec, NAMES) == want


@pytest.mark.parametrize("spec, message", [
    ("fb7:stop@20", "no robot 'fb7' in this run"),
    ("fb1:stop@-3", "non-negative"),
    ("fb1:explode@3", "unknown kind 'explode'"),
    ("fb1:sensor=eyes/drop@3", "sensor=UNIT/MODE"),
    ("fb1:sensor@3", "needs sensor=UNIT/MODE"),
    ("fb1:stop=now@3", "takes no argument"),
    ("fb1 stop 3", "write ROBOT:KIND@T"),
    ("fb1:stop@soon", "'soon' is not a time"),
])
def test_bad_specifications_are_one_clear_error(spec, message):
    with pytest.raises(faults.FaultError, match=message):
        faults.parse(spec, NAMES)


def test_a_fault_before_its_robots_join_is_refused():
    plan = [faults.parse("fb2:join@20", NAMES), faults.parse("fb2:stop@10", NAMES)]
    with pytest.raises(faults.FaultError, match="only joins at t = 20"):
        faults.Schedule(plan)


def test_the_schedule_hands_out_each_fault_once_in_its_tick():
    s = faults.Schedule([faults.parse(x, NAMES) for x in ("fb1:stop@2", "fb0:remove@1", "fb2:stop@1")])
    assert s.due(0.9) == []
    assert [(f.robot, f.kind) for f in s.due(1.0)] == [("fb0", "remove"), ("fb2", "stop")]
    assert [f.robot for f in s.due(5.0)] == ["fb1"] and s.due(9.0) == []


def test_random_failures_are_seeded():
    a = faults.random_failures([f"fb{i}" for i in range(50)], 1.0, 60.0, seed=3)
    assert a == faults.random_failures([f"fb{i}" for i in range(50)], 1.0, 60.0, seed=3)
    assert a != faults.random_failures([f"fb{i}" for i in range(50)], 1.0, 60.0, seed=4)
    assert 15 < len(a) < 45 and all(f.kind == "stop" and 0 <= f.t < 60 for f in a)  # 1 - e^-1 = 63 % of 50
    with pytest.raises(faults.FaultError, match="fail-rate"):
        faults.random_failures(NAMES, -1.0, 60.0, 0)


def test_stop_leaves_a_silent_dead_weight_that_carries_nothing():
    w = touching_world()
    assert w.state().contact.all() and heard_by(w, 0) == {"payload", "fb1", "fb2"}
    faults.apply(w, faults.parse("fb1:stop@0", NAMES))
    before = w.poses()[1].copy()
    w.step({"fb1": (0.2, 0.0)})                                         # its commands are ignored
    g = w.state()
    assert np.allclose(w.poses()[1], before, atol=1e-6)
    assert g.failed[1] and g.present[1] and not g.contact[1] and g.contact[[0, 2]].all()
    assert heard_by(w, 0) == {"payload", "fb2"}                          # its emitter is dead


def test_remove_takes_the_robot_off_the_field():
    w = touching_world()
    faults.apply(w, faults.parse("fb2:remove@0", NAMES))
    g, sensed = w.state(), w.sense()
    assert not g.present[2] and not g.contact[2] and g.failed[2]
    assert sensed.readings["rab"][2] is None and sensed.readings["proximity"][2] is None
    assert heard_by(w, 0) == {"payload", "fb1"}
    # its body is gone: a robot driven through where it stood meets nothing there
    w.step({"fb0": (0.0, 0.0)})
    assert len(w.space.bodies) == 1 + 2 * 2                              # payload + 2 robots (body + control)


def test_sensor_faults_drop_or_freeze_one_sensor():
    w = touching_world()
    faults.apply(w, faults.parse("fb0:sensor=rab/drop@0", NAMES))
    faults.apply(w, faults.parse("fb1:sensor=proximity/freeze@0", NAMES))
    first = w.sense()
    assert first.readings["rab"][0] == [] and heard_by(w, 1) == {"payload", "fb0", "fb2"}
    frozen = first.readings["proximity"][1].intensities.copy()
    for _ in range(10):
        w.step({"fb1": (-0.1, 0.0)})                                     # backs away from the payload
    assert np.array_equal(w.sense().readings["proximity"][1].intensities, frozen)
    assert w.sense().readings["proximity"][2].intensities.max() > 0      # the others' rings still work


def test_a_robot_that_joins_is_not_there_before():
    w = touching_world(absent={"fb2"})
    g = w.state()
    assert not g.present[2] and not g.contact[2] and heard_by(w, 0) == {"payload", "fb1"}
    faults.apply(w, faults.parse("fb2:join@5", NAMES))
    assert w.state().present[2] and w.state().contact[2] and "fb2" in heard_by(w, 0)
    b = Barrier(NAMES, absent={"fb2"})
    b.begin(0, now=0.0)
    assert b.waiting() == ["fb0", "fb1"]
    b.join("fb2", now=1.0)
    b.begin(1, now=1.0)
    assert b.waiting() == NAMES


def test_refinement_rebalances_after_a_robot_is_removed():
    """The closed loop without ROS: 10 robots refining on the peanut, fb3 taken off at 20 s; the other nine no
    longer hear it, drop it from their centroid estimate and re-balance (live supports within 5 mm)."""
    from swarm_studies import offline
    r = offline.run(preset("peanut"), 10, 60.0, seed=0, method="potential-refine", fault_specs=["fb3:remove@20"])
    g = r.world.state()
    assert not g.present[3] and g.contact.sum() == 9
    assert g.com_error <= 0.005


# ---- malicious agents ---------------------------------------------------------------------------------------------
def test_a_liar_announces_ready_contact_and_done_whatever_is_true():
    from swarm_agent import protocol
    from swarm_agent.controller import Controller, Params
    honest, liar = Controller("fb0", Params()), Controller("fb1", Params(attack="lie"))
    assert protocol.decode(honest.broadcast()) == protocol.PeerData(State.ALIGN, 0, False, False)
    assert protocol.decode(liar.broadcast()) == protocol.PeerData(State.DONE, 0, True, True)
    with pytest.raises(ValueError, match="unknown attack 'bite'"):
        Params.from_dict({"attack": "bite"})


@pytest.mark.parametrize("attack", ["push", "drag"])
def test_a_pusher_or_dragger_drives_at_full_speed_once_in_contact(attack):
    import math

    from swarm_agent.controller import Controller, Params, Reading, Sensors
    prox = [0.0] * 24
    prox[0] = prox[23] = 1.0                                   # the payload straight ahead
    c = Controller("fb0", Params(attack=attack, num_robots=1))
    c.state, c.since = State.DONE, 0.0
    left, right = c.step(Sensors(0.0, prox, [Reading("payload", 0.6, 0.0)]))
    v, w = footbot.wheels_to_twist(left, right)
    if attack == "push":                                       # straight on, into the payload
        assert v == pytest.approx(footbot.MAX_WHEEL_SPEED, rel=0.05) and abs(w) < 0.1
    else:                                                      # turning to run along it
        assert abs(w) > 1.0 and math.isfinite(v)
    honest = Controller("fb0", Params(num_robots=1))
    honest.state, honest.since = State.DONE, 0.0
    assert honest.step(Sensors(0.0, prox, [Reading("payload", 0.6, 0.0)])) == (0.0, 0.0)


def test_pushers_never_count_as_carriers():
    w = touching_world()
    w.non_carriers[1] = True
    g = w.state()
    assert g.contact.tolist() == [True, False, True]


# ---- ghosts: a silent peer's body, remembered (controller, pure) -----------------------------------------------------
def side_by_side_world():
    """fb0 and fb1 touching the square's right side, 2 mm apart, facing it; the positioning sensor on."""
    p = preset("square")
    r = p.vertices[:, 0].max() + footbot.RADIUS + 0.005
    poses = [[r, 0.0, np.pi], [r, 2 * footbot.RADIUS + 0.002, np.pi]]
    return World(p, ["fb0", "fb1"], poses, WorldConfig(seed=0, publish_odom=True))


def ghost_after(kind, ghosts=True):
    """fb0's controller hears fb1, fb1 suffers ``kind`` and stays silent past peer_timeout. -> (controller, world)"""
    from swarm_agent.controller import Controller, Params, Sensors
    w = side_by_side_world()
    c = Controller("fb0", Params(ghosts=ghosts, num_robots=2))

    def tick():
        sensed = w.sense()
        c.step(Sensors(sensed.t, **{u.FIELD: u.value(sensed.readings[u.NAME][0]) for u in w.units}))
        w.step({"fb0": (0.0, 0.0)})

    tick()
    faults.apply(w, faults.parse(f"fb1:{kind}@0", ["fb0", "fb1"]))
    while w.t <= c.p.peer_timeout + 0.2:
        tick()
    return c, w


def _toward_fb1(w):
    (x0, y0, yaw0), (x1, y1, _) = w.poses()[0], w.poses()[1]
    return float(np.arctan2(y1 - y0, x1 - x0) - yaw0)


def test_a_stopped_peer_becomes_a_ghost_that_is_not_payload_and_blocks_the_way():
    from swarm_agent.controller.perception import payload_rays, wrap
    c, w = ghost_after("stop")
    assert np.hypot(*(np.array(c.peers.ghosts["fb1"]) - w.poses()[1][:2])) < 0.01      # where its body is
    assert "fb1" in c.peers.ghosts_felt        # a body the ring feels: not counted as a carrier (relay's estimate)
    toward = _toward_fb1(w)
    assert c.motion.blocked([], toward)
    rays = payload_rays(c.p, w.sense().readings["proximity"][0].intensities, list(c.peers.ghost_now))
    assert rays and all(abs(wrap(a - toward)) > 0.5 for a, _ in rays)             # its rays are not the payload


def test_without_ghosts_a_stopped_peer_looks_like_payload():
    from swarm_agent.controller.perception import payload_rays, wrap
    c, w = ghost_after("stop", ghosts=False)
    toward = _toward_fb1(w)
    rays = payload_rays(c.p, w.sense().readings["proximity"][0].intensities, [])
    assert not c.peers.ghosts and any(abs(wrap(a - toward)) < 0.3 for a, _ in rays)


def test_a_removed_peer_leaves_no_ghost():
    c, _ = ghost_after("remove")
    assert "fb1" not in c.peers.ghosts and not c.peers.ghost_now


@pytest.mark.parametrize("specs", [["fb3:stop@20"], ["fb1:stop@20", "fb4:stop@20", "fb7:stop@20"]],
                         ids=["stop 1", "stop 3"])
def test_refinement_rebalances_beside_stopped_robots(specs):
    """The closed loop without ROS: the survivors remember the dead bodies (ghosts), do not take them for the
    payload and re-balance among the ones that carry (within 5 mm; with three dead, two survivors stay wedged behind
    dead bodies, off the payload, and know it)."""
    from swarm_studies import offline
    r = offline.run(preset("peanut"), 10, 60.0, seed=0, method="potential-refine", fault_specs=specs)
    g = r.world.state()
    assert g.viable and g.com_error <= 0.005


# ---- the defence: claims checked against what a robot senses (controller, pure) -------------------------------------
def watch_peer(path, state, t_end=3.0, **params):
    """fb0 standing at the origin (pose known) hears fb1 announcing ``state`` (and contact) while fb1 is at
    ``path(t)``, for ``t_end`` s of 0.1 s ticks. -> fb0's controller."""
    from swarm_agent import protocol
    from swarm_agent.controller import BEACON, Controller, Params, Reading, Sensors
    c = Controller("fb0", Params(num_robots=2, **params))
    data = protocol.encode(state, 0, True, True)
    for k in range(int(round(t_end / 0.1)) + 1):
        t = 0.1 * k
        x, y = path(t)
        rab = [Reading(BEACON, 0.5, 0.0), Reading("fb1", float(np.hypot(x, y)), float(np.arctan2(y, x)), data)]
        c.step(Sensors(t, [0.0] * 24, rab, pose=(0.0, 0.0, 0.0)))
    return c


def test_an_honest_still_peer_is_trusted():
    c = watch_peer(lambda t: (0.0, 0.4), State.DONE)
    assert not c.peers.distrusted and not c.peers.rogue and "fb1" in c.peers.trusted(3.0)


def test_a_peer_announcing_done_while_it_drives_is_distrusted_but_counted_once_still():
    c = watch_peer(lambda t: (0.1 * t, 0.4), State.DONE)                  # 10 cm/s: honest speed, but "DONE"
    assert c.peers.distrusted == {"fb1"} and not c.peers.rogue and "fb1" not in c.peers.trusted(3.0)
    assert math.isnan(c.centroid_error(*c.peers.read(_sensors_at((0.3, 0.4))))[2])  # moving: not counted
    still = watch_peer(lambda t: (min(0.1 * t, 0.2), 0.4), State.DONE, t_end=6.5)   # drives 2 s, then stands
    assert still.peers.distrusted == {"fb1"} and not still.peers.moving["fb1"]
    assert not math.isnan(still.centroid_error(*still.peers.read(_sensors_at((0.2, 0.4))))[2])


def test_a_peer_faster_than_any_honest_agent_is_never_counted():
    c = watch_peer(lambda t: (min(0.3 * t, 0.6), 0.4), State.REFINE, t_end=5.0)   # 30 cm/s, then stands
    assert c.peers.rogue == {"fb1"} and "fb1" in c.peers.distrusted
    assert math.isnan(c.centroid_error(*c.peers.read(_sensors_at((0.6, 0.4))))[2])


def test_without_the_defence_every_claim_is_believed():
    c = watch_peer(lambda t: (min(0.3 * t, 0.6), 0.4), State.DONE, t_end=5.0, distrust=False)
    assert not c.peers.distrusted and not c.peers.rogue and "fb1" in c.peers.trusted(5.0)


def _sensors_at(xy, t=10.0):
    from swarm_agent import protocol
    from swarm_agent.controller import BEACON, Reading, Sensors
    data = protocol.encode(State.DONE, 0, True, True)
    return Sensors(t, [0.0] * 24, [Reading(BEACON, 0.5, 0.0), Reading("fb1", float(np.hypot(*xy)),
                                                                        float(np.arctan2(xy[1], xy[0])), data)],
                   pose=(0.0, 0.0, 0.0))


def test_hold_waits_for_the_others_at_most_hold_timeout():
    from swarm_agent import protocol
    from swarm_agent.controller import BEACON, Controller, Params, Reading, Sensors
    c = Controller("fb0", Params(num_robots=2, goal=(0.0, 0.0), hold_then_refine=True, hold_timeout=5.0))
    c.enter(State.HOLD, 0.0)
    late = protocol.encode(State.GOTO_SLOT, 0, False, False)                # a peer that never gets to its slot
    states = []
    for k in range(61):
        c.step(Sensors(0.1 * k, [0.0] * 24, [Reading(BEACON, 0.5, 0.0), Reading("fb1", 0.4, 1.0, late)],
                       pose=(0.0, 0.0, 0.0)))
        states.append((round(0.1 * k, 1), c.state))
    assert [t for t, s in states if s != State.HOLD][0] == 5.0


def _first_leave(c, pose_at, beacon_range: float, peers=()):
    """Step a controller in GOTO_SLOT for 30 s at the poses ``pose_at(t)``, the beacon ahead and ``peers`` (readings)
    heard: (when, to which state) it first leaves GOTO_SLOT, or (None, its state)."""
    from swarm_agent.controller import BEACON, Reading, Sensors
    for k in range(301):
        t = 0.1 * k
        c.step(Sensors(t, [0.0] * 24, [Reading(BEACON, beacon_range, 0.0), *peers], pose=pose_at(t)))
        if c.state != State.GOTO_SLOT:
            return round(t, 1), c.state
    return None, c.state


def test_a_blocked_slot_is_given_up_for_the_refinement_after_goto_give_up():
    """hybrid: a robot held off its slot (a dead body on it: the pose does not change) goes to READY once it has
    not come 1 cm closer for ``goto_give_up`` s; one that keeps closing in does not; ``oddrugs`` (no refinement)
    keeps trying."""
    from swarm_agent.controller import Controller, Params

    def first_leave(c, pose_at):
        return _first_leave(c, pose_at, 0.8)
    stuck = lambda t: (0.0, 0.0, 0.0)                                      # noqa: E731
    closing = lambda t: (0.008 * t, 0.0, 0.0)                              # noqa: E731  8 mm/s towards the slot
    hybrid = dict(goal=(0.3, 0.0), hold_then_refine=True, goto_give_up=12.0)
    assert first_leave(Controller("fb0", Params(**hybrid)), stuck) == (12.0, State.READY)
    assert first_leave(Controller("fb0", Params(**hybrid)), closing) == (None, State.GOTO_SLOT)
    assert first_leave(Controller("fb0", Params(goal=(0.3, 0.0), replan=True)), stuck) == (None, State.GOTO_SLOT)


@pytest.mark.parametrize("beside, gives_up", [(State.GOTO_SLOT, False), (State.HOLD, True), (None, True)])
def test_a_robot_held_up_by_traffic_far_from_its_slot_does_not_give_it_up(beside, gives_up):
    """hybrid: farther than ``goto_give_up_range`` (0.5 m, along the way the robot travels) from its slot, the
    give-up's clock stands still while a robot beside it is on its way to its own slot (traffic, which moves on); a
    body on the slot stops a robot within a robot's length or two of it. Before, on the machine base at 80 robots
    (seed 0) a robot pushed back 0.72 m from its slot by the stream gave it up at 36 s and ended without contact.
    A robot beside it that holds its slot (or none at all) does not move on before the refinement: the clock runs
    (on the 40-robot tray, seed 0, a robot pressed 1.16 m short against robots holding theirs waited 48 s, and with it
    the whole swarm, until they refined)."""
    from swarm_agent import protocol
    from swarm_agent.controller import Controller, Params, Reading
    held = lambda t: (0.0, 0.0, 0.0)                                       # noqa: E731  1 m short, for 30 s
    back = lambda t: (0.0 if t > 5 else 0.15 * t, 0.0, 0.0)                # noqa: E731  pushed back after 5 s
    peers = [] if beside is None else [Reading("fb1", 2 * footbot.RADIUS + 0.01, 1.5,
                                               protocol.encode(int(beside), 0, False, False))]
    hybrid = dict(goal=(1.0, 0.0), hold_then_refine=True, goto_give_up=12.0)
    want = (12.0, State.READY) if gives_up else (None, State.GOTO_SLOT)
    assert _first_leave(Controller("fb0", Params(**hybrid)), held, 0.8, peers) == want
    assert _first_leave(Controller("fb0", Params(**hybrid)), back, 0.8, peers)[1] == want[1]
    assert _first_leave(Controller("fb0", Params(**hybrid, goto_give_up_range=0.0)), held, 0.8, peers) == \
        (12.0, State.READY)


@pytest.mark.parametrize("kind, gives_up", [("stop", True), (None, False)])
def test_a_robot_held_up_by_a_dead_body_far_from_its_slot_gives_it_up(kind, gives_up):
    """hybrid: ... but a robot beside it that dies is no longer traffic (it is silent), however far the slot: a
    survivor wedged behind a dead body frees itself for the refinement. On the real world's sensors: fb0 on the
    square's side, its slot 1 m on past fb1, held where it is; fb1 beside it, broadcasting that it is on its way to
    its own slot, then stopped or alive, for 30 s."""
    from swarm_agent import protocol
    from swarm_agent.controller import Controller, Params, Sensors
    w = side_by_side_world()
    x0, y0, _ = w.poses()[0]
    c = Controller("fb0", Params(goal=(x0, y0 + 1.0), hold_then_refine=True, goto_give_up=12.0, num_robots=2))
    w.set_rab_data("fb1", protocol.encode(int(State.GOTO_SLOT), 0, False, False))
    left = None
    for k in range(300):
        if kind and k == 1:                            # (after fb0 has heard fb1 once)
            faults.apply(w, faults.parse(f"fb1:{kind}@0", ["fb0", "fb1"]))
        sensed = w.sense()
        c.step(Sensors(sensed.t, **{u.FIELD: u.value(sensed.readings[u.NAME][0]) for u in w.units}))
        if c.state not in (State.APPROACH, State.GOTO_SLOT):
            left = (w.t, c.state)
            break
        w.step({"fb0": (0.0, 0.0)})                    # held where it is, 1 m of way short of its slot
    if gives_up:      # the clock runs from the tick fb1 falls silent: goto_give_up later, READY
        assert left[1] == State.READY and left[0] == pytest.approx(12.1, abs=0.15)
    else:
        assert left is None



def test_a_robot_going_round_a_concave_payload_on_the_outline_lane_does_not_give_its_slot_up():
    """hybrid, lane 'outline': a robot that travels along the lane at 3 cm/s round the outer corner of an L to a
    slot on its inner face moves away from the slot in a straight line for 15 s; its progress is along the lane,
    so it keeps going (before, measured straight, it gave the slot up after goto_give_up: at 80 robots on the L
    38 of 80 robots did, most in their first 30 s). The circle lane still measures straight."""
    from shapely.geometry import Point, Polygon

    from swarm_agent.controller import Controller, Params
    outline = [(0.0, 0.0), (3.0, 0.0), (3.0, 1.0), (1.0, 1.0), (1.0, 3.0), (0.0, 3.0)]
    goal = (1.085, 2.5)                                                    # on the inner face of the upright
    ring = Polygon(outline).buffer(Params().lane_offset, quad_segs=4).exterior
    s0, sg = ring.project(Point(-0.3051, 2.5)), ring.project(Point(*goal))
    way = 1.0 if (sg - s0) % ring.length < ring.length / 2 else -1.0       # the short way round: up, over the top

    def pose_at(t):
        q = ring.interpolate((s0 + way * 0.03 * t) % ring.length)
        return q.x, q.y, 0.0

    def first_leave(**kw):
        return _first_leave(Controller("fb0", Params(goal=goal, hold_then_refine=True, goto_give_up=12.0,
                                                     goto_give_up_range=0.0,     # (the clock runs anywhere)
                                                     lane_outline=tuple(v for xy in outline for v in xy), **kw)),
                            pose_at, 1.5)
    straight = [math.hypot(goal[0] - pose_at(0.1 * k)[0], goal[1] - pose_at(0.1 * k)[1]) for k in range(151)]
    assert min(straight) == straight[0]                   # for 15 s never closer in a straight line than at the start
    assert first_leave() == (None, State.GOTO_SLOT)
    assert first_leave(lane="circle")[1] == State.READY


def test_a_robot_on_its_way_out_to_the_outline_lane_does_not_give_its_slot_up():
    """hybrid, lane 'outline': a robot at the back of a cluster start, 2 m off the payload, drives straight at the
    lane at 3 cm/s; its place along the lane does not change on the way. Its progress counts the way out to the
    lane too (before, only the way along it and in: 12 of 80 robots on the machine base at x2.5 gave their slots up
    at 15 s, all from the back of the cluster, and the last of them reached the payload at 220 s)."""
    from swarm_agent.controller import Controller, Params
    from swarm_core import footbot
    outline = (0.0, 0.0, 3.0, 0.0, 3.0, 1.0, 0.0, 1.0)
    lane = Params().lane_offset

    def pose_at(t):
        return -2.0 + 0.03 * t, 0.5, 0.0                  # straight at the left face, along its normal

    c = Controller("fb0", Params(goal=(3.0 + footbot.RADIUS, 0.5), hold_then_refine=True, goto_give_up=12.0,
                                 goto_give_up_range=0.0, lane_outline=outline))     # (the clock runs anywhere)
    assert -2.0 + 0.03 * 30 < -lane                       # still short of the lane after the 30 s
    assert _first_leave(c, pose_at, 2.0) == (None, State.GOTO_SLOT)

# ---- re-planning (planned methods; controller and slots, pure) ------------------------------------------------------
def hear(c, t, names):
    from swarm_agent import protocol
    from swarm_agent.controller import BEACON, Reading, Sensors
    data = protocol.encode(State.HOLD, 0, False, True)
    rab = [Reading(BEACON, 0.5, 0.0)] + [Reading(n, 0.4, 0.3 * i, data) for i, n in enumerate(names)]
    c.step(Sensors(t, [0.0] * 24, rab, pose=(0.6, 0.0, 0.0)))


def planned(roster):
    from swarm_agent.controller import Controller, Params
    c = Controller("fb0", Params(goal=(0.6, 0.0), replan=True, num_robots=len(roster)))
    c.plan_roster = frozenset(roster)
    return c


def test_a_planned_robot_asks_for_a_new_plan_once_a_peer_has_been_silent_for_peer_timeout():
    c = planned({"fb0", "fb1", "fb2", "fb3"})          # fb3 never heard (it is to join): no reason to re-plan
    asked = []
    for k in range(41):
        t = 0.1 * k
        hear(c, t, ["fb1", "fb2"] if t < 1.0 else ["fb1"])
        if c.replan_request and not asked:
            asked = [t, c.replan_request, c.replan_at]
    assert asked[1] == ("fb0", "fb1") and asked[0] == pytest.approx(0.9 + c.p.peer_timeout, abs=0.11)
    assert asked[2] == pytest.approx(asked[0] + c.p.replan_delay)


def test_a_newcomer_heard_asks_for_a_new_plan():
    c = planned({"fb0", "fb1"})
    hear(c, 0.0, ["fb1"])
    assert c.replan_request is None
    hear(c, 0.1, ["fb1", "fb9"])
    assert c.replan_request == ("fb0", "fb1", "fb9")


def test_a_new_slot_starts_a_new_cycle_at_goto_slot():
    c = planned({"fb0", "fb1", "fb2"})
    c.enter(State.HOLD, 0.0)
    c.set_plan(("fb0", "fb1"), (0.1, -0.4), 5.0)
    assert c.p.goal == (0.1, -0.4) and c.state == State.GOTO_SLOT and c.cycle == 1 and not c.replan_request
    c.set_plan(("fb0",), None, 6.0)                     # planning failed: keep the slot
    assert c.p.goal == (0.1, -0.4) and c.plan_roster == {"fb0"}


def test_every_survivor_computes_the_same_assignment():
    from oddrugs_planner import slots
    p = preset("cross")
    names = [f"fb{i}" for i in range(6)]
    goals = np.array([[np.cos(a), np.sin(a)] for a in np.linspace(0, 2 * np.pi, 6, endpoint=False)]) * 0.6
    desc = slots.plan_description(p, names, goals, "oddrugs", 0)
    new = goals[[0, 2, 4, 5]] * 0.9
    a = slots.reassign(desc, ["fb5", "fb0", "fb4", "fb2"], new)
    b = slots.reassign(desc, ["fb0", "fb2", "fb4", "fb5"], new[::-1])
    assert a == b and sorted(map(tuple, new.round(12))) == sorted(tuple(np.round(g, 12)) for g in a.values())
    assert a["fb0"] == pytest.approx(tuple(new[0]))      # each keeps the slot nearest its old one here


def test_oddrugs_replans_for_the_survivors_of_a_removal():
    """The closed loop without ROS: 10 robots holding OddRuGS slots on the peanut, fb3 taken off at 20 s; the
    nine re-plan and end within 1 cm (without re-planning: 6.4 cm on the graph, docs/results/resilience.md)."""
    from swarm_studies import offline
    p = preset("peanut")
    r = offline.run(p, 10, 60.0, seed=0, method="oddrugs", goals=offline.plan_goals(p, 10, seed=0),
                    fault_specs=["fb3:remove@20"])
    assert all(c.plan_roster == frozenset(f"fb{i}" for i in range(10) if i != 3) for c in r.controllers if
               c.name != "fb3")
    assert r.world.state().com_error <= 0.01



def test_hybrid_replans_for_the_survivors_of_a_removal_by_a_witnessed_loss():
    """hybrid (relay on): fb3 taken off at 20 s on the peanut; the robots near it declare it lost, the declaration is
    relayed, and every survivor ends with the plan for the same nine (a loss is no longer judged by silence alone:
    tests/test_relay.py)."""
    from swarm_studies import offline
    p = preset("peanut")
    r = offline.run(p, 10, 45.0, seed=0, method="hybrid", goals=offline.plan_goals(p, 10, seed=0),
                    fault_specs=["fb3:remove@20"])
    survivors = frozenset(f"fb{i}" for i in range(10) if i != 3)
    assert all(c.plan_roster == survivors for c in r.controllers if c.name != "fb3")
    assert all("fb3" in c.peers.relay.lost for c in r.controllers if c.name != "fb3")
