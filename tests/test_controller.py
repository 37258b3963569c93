"""swarm_agent controller: Eq. 1 and Eq. 2 against hand-computed values, the state machine's transitions."""
import math

import pytest

from swarm_agent import protocol
from swarm_agent.controller import Controller, Params, Reading, Sensors, repulsion, wall_follow_wheels
from swarm_agent.states import State
from swarm_core import footbot

ALIGN, APPROACH, READY, DISPERSE, WALL_FOLLOW, STEP, REFINE, DONE = (
    State.ALIGN, State.APPROACH, State.READY, State.DISPERSE, State.WALL_FOLLOW, State.STEP, State.REFINE, State.DONE)
NOTHING = [0.0] * 24


def touching(front=True):
    """Proximity with the payload right in front (rays 0 and 23 read 1.0, neighbours less)."""
    p = [0.0] * 24
    p[0] = p[23] = 1.0
    p[1] = p[22] = 0.6
    return p


def peer(name, rng, bearing, state, cycle=0, ready=False, contact=True):
    return Reading(name, rng, bearing, protocol.encode(state, cycle, ready, contact))


def test_eq1_repulsion_by_hand():
    # beacon 2 m ahead (b = 4: 4 / 2^2 = 1 pushing back), robot 1 m to the left (a = 1: 1 pushing right)
    rab = [Reading("payload", 2.0, 0.0), Reading("fb1", 1.0, math.pi / 2)]
    fx, fy = repulsion(rab, a=1.0, b=4.0)
    assert fx == pytest.approx(-1.0)
    assert fy == pytest.approx(-1.0)
    # inverse square: half the distance, four times the force
    fx2, _ = repulsion([Reading("fb1", 0.5, 0.0)], a=1.0, b=0.0)
    fx1, _ = repulsion([Reading("fb1", 1.0, 0.0)], a=1.0, b=0.0)
    assert fx2 == pytest.approx(4 * fx1) == pytest.approx(-4.0)


def test_eq2_wheels_by_hand():
    # c_t = 10, o = 0.5, p_s = 0.8: inner = 10 * 0.3 + 1 = 4 cm/s; outer 3 cm/s; inside on the left
    left, right = wall_follow_wheels(True, 0.8, 3.0, 1.0, 10.0, 0.5)
    assert left == pytest.approx(0.04) and right == pytest.approx(0.03)
    left, right = wall_follow_wheels(False, 0.5, 3.0, 1.0, 10.0, 0.5)
    assert left == pytest.approx(0.03) and right == pytest.approx(0.01)


def test_align_then_approach_then_ready_on_contact():
    c = Controller("fb0", Params(num_robots=2))
    beacon_left = [Reading("payload", 1.0, 1.0)]
    left, right = c.step(Sensors(0.0, NOTHING, beacon_left))
    assert c.state == ALIGN and right > left                # turning left, towards the beacon
    c.step(Sensors(0.1, NOTHING, [Reading("payload", 1.0, 0.05)]))
    assert c.state == APPROACH
    left, right = c.step(Sensors(0.2, NOTHING, [Reading("payload", 1.0, 0.0)]))
    assert left == pytest.approx(right) and left > 0       # straight ahead
    c.step(Sensors(0.3, touching(), [Reading("payload", 0.6, 0.0)]))
    assert c.state == READY and c.ready
    assert protocol.decode(c.broadcast()).ready


def test_contact_with_a_robot_is_not_contact_with_the_payload():
    c = Controller("fb0", Params(num_robots=2))
    c.state = APPROACH
    # the front rays see something 1 cm away, but RAB says a robot is right there: not the payload
    c.step(Sensors(0.0, touching(), [Reading("payload", 1.0, 0.0), peer("fb1", 2 * footbot.RADIUS + 0.01, 0.0, APPROACH)]))
    assert c.state == APPROACH


def ready_robot(num_robots=3, **kw):
    c = Controller("fb0", Params(num_robots=num_robots, **kw))
    c.state = APPROACH
    c.step(Sensors(0.0, touching(), [Reading("payload", 0.6, 0.0)]))
    assert c.state == READY
    return c


def test_all_ready_starts_dispersion():
    c = ready_robot()
    rab = [Reading("payload", 0.6, 0.0), peer("fb1", 0.8, 2.0, APPROACH), peer("fb2", 0.8, -2.0, READY, ready=True)]
    c.step(Sensors(0.1, touching(), rab))
    assert c.state == READY                                   # fb1 is not ready yet
    rab[1] = peer("fb1", 0.8, 2.0, READY, ready=True)
    c.step(Sensors(0.2, touching(), rab))
    assert c.state == DISPERSE


def test_ready_waits_for_the_swarm_size():
    c = ready_robot(num_robots=3)
    rab = [Reading("payload", 0.6, 0.0), peer("fb1", 0.8, 2.0, READY, ready=True)]
    c.step(Sensors(0.1, touching(), rab))
    assert c.state == READY                                   # only 2 of 3 known


def test_a_silent_robot_is_no_longer_waited_for():
    c = ready_robot(num_robots=2, peer_timeout=2.0)
    c.step(Sensors(0.1, touching(), [Reading("payload", 0.6, 0.0), peer("fb1", 0.8, 2.0, APPROACH)]))
    assert c.state == READY
    # fb1's heartbeat (its RAB emission) stops: after peer_timeout it is gone, and no longer counted in num_robots
    t = 0.2
    while c.state == READY and t < 40:
        c.step(Sensors(t, touching(), [Reading("payload", 0.6, 0.0)]))
        t += 0.1
    assert c.state == DISPERSE
    assert t == pytest.approx(0.1 + c.p.peer_timeout, abs=0.25)


def test_missing_robot_never_blocks_ready_forever():
    c = ready_robot(num_robots=5, ready_timeout=3.0)
    t = 0.1
    # a peer that stays "not ready" forever (e.g. stuck behind others) stops blocking after ready_timeout
    while c.state == READY and t < 10:
        c.step(Sensors(t, touching(), [Reading("payload", 0.6, 0.0), peer("fb1", 1.5, 2.0, APPROACH)]))
        t += 0.1
    assert c.state == DISPERSE and t == pytest.approx(3.1, abs=0.15)


def test_timers_drive_disperse_wall_follow_step_and_done():
    c = ready_robot(num_robots=1, disperse_time=1.0, wall_follow_time=0.5, step_time=0.3, loops=1)
    seen = []
    t = 0.1
    while c.state != DONE and t < 10:
        c.step(Sensors(t, touching(), [Reading("payload", 0.6, 0.0)]))
        if not seen or seen[-1][1] != c.state:
            seen.append((round(t, 1), c.state))
        t += 0.1
    states = [s for _, s in seen]
    assert states == [DISPERSE, WALL_FOLLOW, STEP, READY, DISPERSE, DONE] or \
        states == [DISPERSE, WALL_FOLLOW, STEP, APPROACH, READY, DISPERSE, DONE]
    times = dict((s, t) for t, s in seen)
    assert times[WALL_FOLLOW] == pytest.approx(1.1, abs=0.11)
    assert times[STEP] == pytest.approx(1.6, abs=0.11)
    assert c.cycle == 1


def test_refine_option_ends_in_refine():
    c = ready_robot(num_robots=1, disperse_time=0.2, loops=0, refine=True)
    for k in range(1, 6):
        c.step(Sensors(0.1 * k, touching(), [Reading("payload", 0.6, 0.0)]))
    assert c.state == REFINE


def test_disperse_slides_away_from_a_close_robot():
    c = Controller("fb0", Params(num_robots=1))
    c.state = DISPERSE
    c.since = 0.0
    # payload on the robot's left (rays around +pi/2), another robot close behind (bearing pi): the tangential
    # repulsion pushes it forwards, i.e. counter-clockwise with the payload on its left
    p = [0.0] * 24
    p[5] = p[6] = 1.0
    rab = [Reading("payload", 0.6, math.pi / 2), peer("fb1", 0.3, math.pi, DISPERSE)]
    left, right = c.step(Sensors(0.1, p, rab))
    assert left > 0 and right > 0 and c.side == 1


def test_params_reject_unknown_names():
    with pytest.raises(ValueError, match="unknown controller parameter"):
        Params.from_dict({"speed": 1})


def test_protocol_round_trip_and_foreign_bytes():
    d = protocol.decode(protocol.encode(DISPERSE, 300, True, False))
    assert d.state == DISPERSE and d.cycle == 300 % 256 and d.ready and not d.contact
    assert protocol.decode(b"") is None and protocol.decode(b"hello") is None


def test_contact_has_hysteresis():
    c = ready_robot(num_robots=2)
    weaker = [0.0] * 24
    weaker[0] = weaker[23] = 0.4           # below the threshold (0.5) but above the release (0.25): still touching
    c.step(Sensors(0.1, weaker, [Reading("payload", 0.6, 0.0)]))
    assert c.contact
    weaker[0] = weaker[23] = 0.2
    c.step(Sensors(0.2, weaker, [Reading("payload", 0.6, 0.0)]))
    assert not c.contact
    weaker[0] = weaker[23] = 0.4           # coming back: 0.4 is not enough to count as touching again
    c.step(Sensors(0.3, weaker, [Reading("payload", 0.6, 0.0)]))
    assert not c.contact


def test_refine_leaves_the_cross_local_minimum_by_exploring():
    """Three robots on the cross: one dispersion leaves them on three arms with the error normal to every side
    (no gradient). Without exploration refinement stays there (about 3.5 cm); with it, it gets under 5 mm."""
    from swarm_core.payload import preset
    from swarm_studies.offline import run
    base = dict(loops=0, refine=True)
    stuck = run(preset("cross"), 3, 60.0, "cluster", 0, dict(base, explore_time=0.0))
    freed = run(preset("cross"), 3, 60.0, "cluster", 0, base)
    assert stuck.com_error[-1] > 0.02
    assert freed.com_error[-1] < 0.005


def test_refine_blocked_by_a_neighbour_makes_room_once_the_swarm_is_stuck():
    """The error says 'go ahead' but a touching neighbour is right ahead: the robot waits; once the estimated error
    has not fallen for explore_after seconds it explores the other way, making room."""
    c = Controller("fb0", Params(num_robots=2, refine=True))
    c.state, c.since, c.contact = REFINE, 0.0, True
    p = [0.0] * 24
    p[5] = p[6] = 1.0                                      # the payload on the robot's left: ccw = straight ahead
    gap = 2 * footbot.RADIUS + 0.01                        # the neighbour touches it, straight ahead
    rab = [Reading("payload", math.hypot(0.2, 0.5), math.atan2(0.5, 0.2)), peer("fb1", gap, 0.0, REFINE)]
    moving_at = None
    for k in range(80):
        left, right = c.step(Sensors(0.1 * k, p, rab))
        if (left, right) != (0.0, 0.0) and moving_at is None:
            moving_at = 0.1 * k
    assert moving_at is not None and moving_at >= c.p.explore_after - 1e-9
    assert c.refine.explore_dir == -1                            # away from the neighbour


def done_robot(**kw):
    """A robot that has finished (DONE) hearing fb1 and fb2."""
    c = Controller("fb0", Params(num_robots=3, disperse_time=0.5, loops=0, **kw))
    c.state, c.since = DISPERSE, 0.0
    rab = [Reading("payload", 0.6, 0.0), peer("fb1", 0.8, 2.0, DISPERSE), peer("fb2", 0.8, -2.0, DISPERSE)]
    t = 0.0
    while c.state != DONE:
        c.step(Sensors(t, touching(), rab))
        t += 0.1
    return c, rab, t


def test_a_finished_robot_re_disperses_when_a_peer_falls_silent():
    c, rab, t = done_robot(adapt=True)
    quiet = rab[:2]                                                  # fb2 is no longer heard
    while c.state == DONE and t < 10:
        c.step(Sensors(t, touching(), quiet))
        t += 0.1
    assert c.state == DISPERSE
    assert t == pytest.approx(c.transitions[-2][0] + c.p.peer_timeout, abs=0.25)   # after peer_timeout, not before
    while c.state == DISPERSE and t < 20:                            # one more dispersion, then DONE again
        c.step(Sensors(t, touching(), quiet))
        t += 0.1
    assert c.state == DONE


def test_a_finished_robot_re_disperses_for_a_newcomer_and_not_without_adapt():
    c, rab, t = done_robot(adapt=True)
    c.step(Sensors(t, touching(), rab + [peer("fb3", 0.9, 1.0, APPROACH, contact=False)]))
    assert c.state == DISPERSE
    c, rab, t = done_robot(adapt=False)
    for k in range(40):
        c.step(Sensors(t + 0.1 * k, touching(), rab[:2] + [peer("fb3", 0.9, 1.0, APPROACH)]))
    assert c.state == DONE


# ---- large swarms (issue #24, item 7): the detour round a crowd, pushing along a packed row, room for outsiders ----
R2 = 2 * footbot.RADIUS


def approaching(**kw):
    c = Controller("fb0", Params(num_robots=6, **kw))
    c.state, c.since = APPROACH, 0.0
    return c


def test_detour_goes_round_a_robot_in_the_way_on_the_side_with_fewer_robots():
    """The beacon straight ahead, a ready robot touching this one right in front, three more to the right: with
    ``detour`` the robot turns to go round on the left; once nothing is in the way it heads for the beacon."""
    crowd = [peer(f"fb{i}", 1.0, -1.0 - 0.1 * i, READY, ready=True) for i in range(2, 5)]
    rab = [Reading("payload", 1.0, 0.0), peer("fb1", R2 + 0.01, 0.0, READY, ready=True), *crowd]
    c = approaching(detour=True)
    left, right = c.step(Sensors(0.0, NOTHING, rab))
    assert right - left > 0.1 and c.approach.detour_side == 1            # turning left, round the robot ahead
    left, right = c.step(Sensors(0.1, NOTHING, [rab[0], *crowd]))
    assert left == pytest.approx(right) and left > 0 and c.approach.detour_side == 0
    mirrored = [r._replace(bearing=-r.bearing) for r in rab]      # the crowd on the left: round on the right
    c = approaching(detour=True)
    left, right = c.step(Sensors(0.0, NOTHING, mirrored))
    assert left - right > 0.1 and c.approach.detour_side == -1


def test_detour_keeps_its_side_round_a_crowd_through_a_moment_of_free_way():
    """Going round a crowd's rows, the way in is free for a tick between two of them, then blocked again with most
    robots heard on the side it is going: it keeps going round the way it chose. Before, the side was chosen again
    at each new block, and the 80-robot L's last robots went up and down outside a packed face for 100 s
    (``detour_hold``, off by default: docs/controller.md)."""
    crowd = [peer(f"fb{i}", 1.0, -1.0 - 0.1 * i, READY, ready=True) for i in range(2, 5)]
    ahead = peer("fb1", R2 + 0.01, 0.0, READY, ready=True)
    c = approaching(detour=True, detour_hold=3.0)
    c.step(Sensors(0.0, NOTHING, [Reading("payload", 1.0, 0.0), ahead, *crowd]))
    assert c.approach.detour_side == 1
    left, right = c.step(Sensors(0.1, NOTHING, [Reading("payload", 1.0, 0.0), *crowd]))
    assert left == pytest.approx(right) and left > 0 and c.approach.detour_side == 1   # in, the side kept
    mirrored = [r._replace(bearing=-r.bearing) for r in crowd]         # now most of them on the left
    left, right = c.step(Sensors(0.2, NOTHING, [Reading("payload", 1.0, 0.0), ahead, *mirrored]))
    assert c.approach.detour_side == 1 and right - left > 0.1             # still round on the left
    c.step(Sensors(3.3, NOTHING, [Reading("payload", 1.0, 0.0), *crowd]))
    c.step(Sensors(3.3 + c.p.detour_hold, NOTHING, [Reading("payload", 1.0, 0.0), *crowd]))
    assert c.approach.detour_side == 0                                    # free for detour_hold: a new choice


def test_detour_keeps_its_side_once_it_has_turned_back_detour_reversals_times():
    """A robot going round a packed face whose crowd count tips the other way at each end turned back and forth for
    120 s (a generated case: two discs, 10 robots). After ``detour_reversals`` reversals on the way in the side is
    kept, through free ways and counts the other way, until the robot reaches the payload; then a new choice."""
    crowd = [peer(f"fb{i}", 1.0, -1.0 - 0.1 * i, READY, ready=True) for i in range(2, 5)]
    mirrored = [r._replace(bearing=-r.bearing) for r in crowd]
    ahead = peer("fb1", R2 + 0.01, 0.0, READY, ready=True)
    c = approaching(detour=True)
    t, sides = 0.0, []
    for k in range(c.p.detour_reversals + 2):
        c.step(Sensors(t, NOTHING, [Reading("payload", 1.0, 0.0), ahead, *(crowd if k % 2 == 0 else mirrored)]))
        sides.append(c.approach.detour_side)
        c.step(Sensors(t + 0.1, NOTHING, [Reading("payload", 1.0, 0.0), *crowd]))   # a tick of free way
        t += 0.2
    n = c.p.detour_reversals
    assert sides[:n + 1] == [1, -1] * (n // 2) + [1] and sides[n + 1] == 1    # reversed n times, then kept
    assert c.approach.detour_side == 1                                        # kept through the free way too
    c.step(Sensors(t, [1.0] + [0.0] * 23, [Reading("payload", 1.0, 0.0), *crowd]))   # touching the payload
    assert c.state == READY
    c.state = APPROACH                                                        # pushed off, on its way in again
    c.step(Sensors(t + 0.1, NOTHING, [Reading("payload", 1.0, 0.0), ahead, *mirrored]))
    assert c.approach.detour_side == -1                                       # a new choice


def test_detour_takes_a_gap_wide_enough_for_the_robot():
    """Two touching robots 4R apart, one of them across the way to the beacon (up and to the left): the robot goes
    in through the gap between them (straight ahead), not round them."""
    a = peer("fb1", math.hypot(0.09, 0.172), math.atan2(0.172, 0.09), READY, ready=True)
    b = peer("fb2", math.hypot(0.09, 0.172), math.atan2(-0.172, 0.09), READY, ready=True)
    c = approaching(detour=True)
    left, right = c.step(Sensors(0.0, NOTHING, [Reading("payload", 1.0, 0.5), a, b]))
    assert left == pytest.approx(right, abs=0.01) and left > 0 and c.approach.detour_side == 0


def refining(**kw):
    """A robot in REFINE with the payload on its left (counter-clockwise = straight ahead) and no error along it."""
    c = Controller("fb0", Params(num_robots=3, refine=True, **kw))
    c.state, c.since, c.contact = REFINE, 0.0, True
    p = [0.0] * 24
    p[5] = p[6] = 1.0
    return c, p


def test_refine_push_a_blocked_neighbour_behind_makes_this_one_make_way():
    behind = Reading("fb1", R2 + 0.01, math.pi, protocol.encode(REFINE, 0, True, True, push=1))
    mid = (R2 + 0.01) / 2                                        # the centroid of the two: no error along it
    beacon = Reading("payload", math.hypot(mid, 0.5), math.atan2(0.5, -mid))
    c, p = refining(refine_push=True)
    left, right = c.step(Sensors(0.0, p, [beacon, behind]))
    assert left > 0 and right > 0                                # sliding ccw, away from the pusher
    still, p = refining()
    assert still.step(Sensors(0.0, p, [beacon, behind])) == (0.0, 0.0)
    ahead = peer("fb2", R2 + 0.01, 0.0, REFINE, contact=False)   # boxed in: it passes the push on
    c.step(Sensors(0.1, p, [beacon, behind, ahead]))
    assert protocol.decode(c.broadcast()).push == 1


def test_refine_push_a_gradient_all_but_normal_to_the_side_does_not_hold_a_packed_row_back():
    """The estimated error is nearly normal to this robot's side, with 2 % of it along the payload towards the
    pusher (at 80 robots the surface bearing's noise gives that much): the robot makes way. Before, any gradient
    above the dead band the other way held it, and two packed rows stalled the machine base at 0.25 m, their pushes
    stopped by the first robot of the face between them. A gradient of 10 % of the error still holds."""
    behind = Reading("fb1", R2 + 0.01, math.pi, protocol.encode(REFINE, 0, True, True, push=1))
    mid = (R2 + 0.01) / 2

    def beacon(along):                                       # the CoM beacon: error (along, -0.5) in base_link
        return Reading("payload", math.hypot(mid + along, 0.5), math.atan2(0.5, -mid - along))
    c, p = refining(refine_push=True)
    left, right = c.step(Sensors(0.0, p, [beacon(0.01), behind]))
    assert c.estimate[0] == pytest.approx(0.01, abs=1e-6) and left > 0 and right > 0   # makes way, ccw
    c, p = refining(refine_push=True)
    assert c.step(Sensors(0.0, p, [beacon(0.05), behind])) == (0.0, 0.0)                # holds: blocked by it
    assert protocol.decode(c.broadcast()).push == -1


def test_refine_room_carriers_slide_away_from_a_peer_out_of_contact():
    outsider = Reading("fb1", R2 + 0.02, math.atan2(-0.17, -0.1), protocol.encode(State.APPROACH, 0, False, False))
    beacon = Reading("payload", 0.5, math.pi / 2)                # the robot alone carries, right at the CoM's side
    c, p = refining(refine_room=0.1)
    left, right = c.step(Sensors(0.0, p, [beacon, outsider]))
    assert left > 0 and right > 0                                # away from the outsider behind it
    still, p = refining()
    assert still.step(Sensors(0.0, p, [beacon, outsider])) == (0.0, 0.0)


def test_protocol_carries_push_and_room():
    for push in (-1, 0, 1):
        for room in (False, True):
            d = protocol.decode(protocol.encode(REFINE, 3, True, False, push=push, room=room))
            assert (d.state, d.cycle, d.ready, d.contact, d.push, d.room) == (REFINE, 3, True, False, push, room)


# ---- the planned methods' travel lane (GOTO_SLOT) -------------------------------------------------------------------
def test_the_outline_lane_follows_the_payload_the_short_way_round_then_leaves_it_for_the_slot():
    """``lane_outline``: a 3 m x 0.5 m payload whose CoM is at one end, a robot above its other end and a slot on
    the far side of its middle. The steering target is on the lane (``lane_offset`` off the outline), ahead the
    short way round, where the circle round the CoM would send the robot out 1.9 m from it; within ``lane_join``
    of the slot along the lane, the target is the slot."""
    from shapely.geometry import Point, Polygon
    outline = Polygon([(-1.5, -0.25), (1.5, -0.25), (1.5, 0.25), (-1.5, 0.25)])
    goal = (0.0, -0.25 - footbot.RADIUS - 0.002)
    c = Controller("fb0", Params(num_robots=2, goal=goal,
                                 lane_outline=tuple(v for xy in outline.exterior.coords[:-1] for v in xy)))
    slots = c.slots
    tx, ty = slots._outline_target(-1.2, 0.6, *goal)
    assert outline.exterior.distance(Point(tx, ty)) == pytest.approx(c.p.lane_offset, abs=0.01)   # (corners: chords)
    assert tx < -1.2 and ty > 0.0                           # round the near (left) end: the short way to the slot
    tx, ty = slots._outline_target(-1.6, -0.4, *goal)     # past the left end, below it: along the bottom
    assert tx > -1.6 and ty < -0.25
    assert slots._outline_target(-0.05, -0.25 - c.p.lane_offset, *goal) == goal    # beside the slot: in to it
    left, right = c.step(Sensors(0.0, NOTHING, [Reading("payload", 1.6, 0.0)], pose=(-1.2, 0.6, math.pi)))
    assert c.state == State.GOTO_SLOT and left > 0 and right > 0                      # heading for the lane


def test_the_lane_is_outline_or_circle():
    assert Params().lane == "outline"
    assert Params.from_dict({"lane": "circle"}).lane == "circle"
    with pytest.raises(ValueError, match="unknown lane 'ring'; choose one of outline, circle"):
        Params.from_dict({"lane": "ring"})
