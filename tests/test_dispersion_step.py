"""The paper's dispersion read literally (``dispersion: step``): face F_i of Eq. 1, take a bounded step, come back.

A tiny kinematic world (a unicycle robot among fixed emitters) turns the controller's wheel commands into motion and
its position into range-and-bearing readings, so the step is checked where it happens: in the world frame.
"""
import math

import pytest

from swarm_agent import methods, protocol
from swarm_agent.controller import BEACON, DISPERSIONS, Controller, Params, Percept, Reading, Sensors
from swarm_agent.states import State
from swarm_core import footbot

DT = 0.1
NOTHING = [0.0] * 24


def touching():
    p = [0.0] * 24
    p[0] = p[23] = 1.0
    p[1] = p[22] = 0.6
    return p


def readings(pose, emitters):
    """Range-and-bearing readings at ``pose`` (x, y, yaw) of fixed emitters {name: (x, y)}."""
    x, y, yaw = pose
    out = []
    for name, (ex, ey) in emitters.items():
        data = b"" if name == BEACON else protocol.encode(State.DISPERSE, 0, True, False)
        out.append(Reading(name, math.hypot(ex - x, ey - y), math.atan2(ey - y, ex - x) - yaw, data))
    return out


def world_force(pose, emitters, a, b):
    """Eq. 1 by hand, in the world frame: b/d^2 away from the beacon, a/d^2 away from each robot."""
    fx = fy = 0.0
    for name, (ex, ey) in emitters.items():
        dx, dy = pose[0] - ex, pose[1] - ey
        d = math.hypot(dx, dy)
        k = (b if name == BEACON else a) / d ** 2
        fx, fy = fx + k * dx / d, fy + k * dy / d
    return fx, fy


def one_step(params, pose, emitters):
    """Run a dispersing robot (no payload in proximity range) until its first step is over; -> (start, end) poses."""
    c = Controller("fb0", params)
    c.state, c.since = State.DISPERSE, 0.0
    x, y, yaw = pose
    start = None
    t = 0.0
    while t < 20.0:
        left, right = c.step(Sensors(t, NOTHING, readings((x, y, yaw), emitters)))
        if c.dispersion.phase == "go" and start is None:
            start = (x, y)
        if c.dispersion.phase == "back":
            break
        v, w = footbot.wheels_to_twist(left, right)
        x, y, yaw = x + v * math.cos(yaw) * DT, y + v * math.sin(yaw) * DT, yaw + w * DT
        t += DT
    assert c.dispersion.phase == "back", "the step never ended"
    return start, (x, y)


def test_the_step_goes_along_f_i():
    # beacon at the origin (b = 2), robot at (1, 0) facing +y, a peer at (1, 0.5) (a = 1):
    # F = 2/1 * (1, 0) + 1/0.25 * (0, -1) = (2, -4), i.e. away from the beacon and down, away from the peer
    p = Params(dispersion="step", a=1.0, b=2.0, step_length=0.04, step_gain=0.005)
    emitters = {BEACON: (0.0, 0.0), "fb1": (1.0, 0.5)}
    fx, fy = world_force((1.0, 0.0), emitters, p.a, p.b)
    assert (fx, fy) == pytest.approx((2.0, -4.0))
    start, end = one_step(p, (1.0, 0.0, math.pi / 2), emitters)
    assert start == pytest.approx((1.0, 0.0), abs=1e-9)      # it turned in place first
    heading = math.atan2(end[1] - start[1], end[0] - start[0])
    assert abs(math.remainder(heading - math.atan2(fy, fx), 2 * math.pi)) <= p.face_tolerance


@pytest.mark.parametrize("peer_y, capped", [(0.2, True), (1.2, False)])
def test_the_step_is_bounded(peer_y, capped):
    """step_gain * |F|, capped at step_length: a close peer (|F| = 25) gives the cap, a far one (|F| = 0.69) less."""
    p = Params(dispersion="step", a=1.0, b=0.0, step_length=0.03, step_gain=0.02, step_speed=0.05)
    emitters = {BEACON: (0.0, 0.0), "fb1": (1.0, peer_y)}
    force = math.hypot(*world_force((1.0, 0.0), emitters, p.a, p.b))
    expected = p.step_length if capped else p.step_gain * force
    assert (expected == p.step_length) == capped and expected < p.step_length + 1e-12
    start, end = one_step(p, (1.0, 0.0, 0.0), emitters)
    assert math.dist(start, end) == pytest.approx(expected, abs=p.step_speed * DT + 1e-9)


def test_in_contact_the_part_into_the_payload_is_dropped():
    """The payload straight ahead (surface at 0 rad, in contact), b = 0: a peer's push is kept where it points away
    from the payload and loses its part into the payload where it points in."""
    c = Controller("fb0", Params(dispersion="step", a=1.0, b=0.0))
    c.contact = True

    def force(bearing):
        peer = Reading("fb1", 0.5, bearing, protocol.encode(State.DISPERSE, 0, True, True))
        return c.dispersion.step_force(Percept(Sensors(0.0, touching(), []), Reading(BEACON, 0.6, 0.0), [peer], [], 1.0, 0.0,
                                    0.0))
    # 1/0.5^2 = 4 away from the peer; a peer ahead-left (45 deg) pushes back-right: all of it kept
    assert force(math.pi / 4) == pytest.approx((-2 * math.sqrt(2), -2 * math.sqrt(2)))
    # a peer behind-left (135 deg) pushes forwards-right: the forward part (into the payload) is dropped
    fx, fy = force(3 * math.pi / 4)
    assert fx == pytest.approx(0.0, abs=1e-12) and fy == pytest.approx(-2 * math.sqrt(2))


def ready_robot(**kw):
    c = Controller("fb0", Params(num_robots=1, dispersion="step", **kw))
    c.state = State.APPROACH
    c.step(Sensors(0.0, touching(), [Reading(BEACON, 0.6, 0.0)]))
    assert c.state == State.READY
    return c


def test_the_loop_order_and_its_timers():
    """disperse (t_d) -> wall follow (t_f) -> step -> align -> approach -> ... -> done, as the paper's loop."""
    c = ready_robot(disperse_time=1.0, wall_follow_time=0.5, loops=1, b=0.0)   # nothing pushes: steps end at once
    seen, t = [], 0.1
    while c.state != State.DONE and t < 10:
        c.step(Sensors(t, touching(), [Reading(BEACON, 0.6, 0.0)]))
        if not seen or seen[-1][1] != c.state:
            seen.append((round(t, 1), c.state))
        t += 0.1
    states = [s for _, s in seen]
    assert states == [State.DISPERSE, State.WALL_FOLLOW, State.STEP, State.ALIGN, State.APPROACH, State.READY,
                      State.DISPERSE, State.DONE]
    times = {s: t for t, s in seen[:4]}
    assert times[State.WALL_FOLLOW] == pytest.approx(1.1, abs=0.11)        # t_d after DISPERSE began at 0.1
    assert times[State.STEP] == pytest.approx(1.6, abs=0.11)               # t_f after that
    assert seen[-1][0] - seen[-2][0] == pytest.approx(1.0, abs=0.11)       # the last dispersion, t_d again
    assert c.cycle == 1


def test_a_step_that_cannot_be_made_ends_at_step_timeout():
    # the peer behind pushes forwards, but the readings never change (the robot cannot turn in this feed): the
    # STEP state gives up after step_timeout and the loop goes on
    c = Controller("fb0", Params(num_robots=1, dispersion="step", step_timeout=1.5, b=0.0))
    c.state, c.since = State.STEP, 0.0
    peer = Reading("fb1", 0.4, 0.5, protocol.encode(State.STEP, 0, False, True))
    t = 0.0
    while c.state == State.STEP and t < 5:
        c.step(Sensors(t, NOTHING, [Reading(BEACON, 0.6, 0.0), peer]))
        t += 0.1
    assert c.state == State.ALIGN and t == pytest.approx(1.6, abs=0.11)


def test_a_dispersion_ends_back_on_the_payload():
    """t_d over while a robot is off the payload: it approaches first and only then leaves DISPERSE."""
    c = ready_robot(disperse_time=0.5, loops=0, b=0.0)
    c.step(Sensors(0.1, touching(), [Reading(BEACON, 0.6, 0.0)]))
    assert c.state == State.DISPERSE
    c.step(Sensors(0.7, NOTHING, [Reading(BEACON, 0.6, 0.0)]))
    assert c.state == State.DISPERSE and c.dispersion.phase == "back"
    c.step(Sensors(0.8, touching(), [Reading(BEACON, 0.5, 0.0)]))
    assert c.state == State.DONE


def test_each_dispersion_has_its_defaults_and_explicit_values_win():
    m = methods.get("potential")
    assert m.params_with({"dispersion": "slide"}).b == Params.b
    step = m.params_with({"dispersion": "step"})
    assert step.dispersion == "step" and step.b == DISPERSIONS["step"].params.get("b", Params.b)
    assert m.params_with({"dispersion": "step", "b": 0.25}).b == 0.25
    with pytest.raises(ValueError, match="unknown dispersion 'hop'"):
        m.params_with({"dispersion": "hop"})


def payload_on_the_left():
    p = [0.0] * 24
    p[5] = p[6] = 1.0
    return p


def test_the_step_state_steps_from_its_first_tick_never_slides():
    """t_f over: STEP's first command is the step's own (here, F points straight ahead: drive straight at
    step_speed), not the slide's tangential drive at the slide's speed (the one-tick slide of the step reading)."""
    c = Controller("fb0", Params(num_robots=1, dispersion="step", b=0.0, wall_follow_time=0.5))
    c.state, c.since, c.contact = State.WALL_FOLLOW, 0.0, True
    behind = Reading("fb1", 0.3, math.pi, protocol.encode(State.WALL_FOLLOW, 0, True, True))
    left, right = c.step(Sensors(0.6, payload_on_the_left(), [Reading(BEACON, 0.6, math.pi / 2), behind]))
    assert c.state == State.STEP
    assert (left, right) == pytest.approx(footbot.twist_to_wheels(c.p.step_speed, 0.0))


def test_the_step_turns_at_the_wheels_limit():
    """Facing F: the rest of the turn in one 10 Hz tick, up to the wheels' limit (0.30 m/s each way)."""
    c = Controller("fb0", Params(dispersion="step"))
    left, right = c.dispersion.turn(math.pi / 2)
    assert (left, right) == pytest.approx((-footbot.MAX_WHEEL_SPEED, footbot.MAX_WHEEL_SPEED), abs=1e-3)
    _, w = footbot.wheels_to_twist(*c.dispersion.turn(0.3))
    assert w == pytest.approx(0.3 / 0.1)


@pytest.mark.parametrize("reading, moves", [("slide", True), ("step", False)])
def test_ready_robots_make_room_only_in_the_slide(reading, moves):
    """READY while a peer is still on its way: the slide's robots slide aside to make room (this project's), the
    step's wait still, as the paper's do."""
    c = methods.get("potential").controller("fb0", methods.get("potential").params_with(
        {"dispersion": reading, "num_robots": 2}))
    c.state = State.APPROACH
    rab = [Reading(BEACON, 0.6, math.pi / 2), Reading("fb1", 0.3, math.pi, protocol.encode(State.APPROACH, 0, False,
                                                                                          False))]
    c.step(Sensors(0.0, payload_on_the_left(), rab))
    assert c.state == State.READY
    left, right = c.step(Sensors(0.1, payload_on_the_left(), rab))
    assert c.state == State.READY and ((left, right) != (0.0, 0.0)) == moves


def test_the_continuous_reading_disperses_on_contact_and_never_stops_to_rearrange():
    """continuous: no wait in READY (a peer still on its way), then DISPERSE for good: no wall-follow, no DONE."""
    m = methods.get("potential")
    c = m.controller("fb0", m.params_with({"dispersion": "continuous", "num_robots": 3}))
    c.state = State.APPROACH
    on_its_way = Reading("fb1", 0.8, 2.0, protocol.encode(State.APPROACH, 0, False, False))
    seen, t = set(), 0.0
    while t < 60:
        c.step(Sensors(t, touching(), [Reading(BEACON, 0.6, 0.0), on_its_way]))
        seen.add(c.state)
        t += 0.1
    assert seen == {State.READY, State.DISPERSE} and c.state == State.DISPERSE
