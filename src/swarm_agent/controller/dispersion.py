"""DISPERSE and STEP, the paper's Eq. 1 (inverse-square repulsion), in its two readings, and the loop they make
with WALL_FOLLOW (the next cycle, or the end: DONE or REFINE). Pure.

Eq. 1: ``F_i = b / d_ip^2 * v_pi + sum_j a / d_ij^2 * v_ji`` with ``v_pi`` the unit vector from the payload beacon
to robot i and ``v_ji`` from robot j to robot i, all from range-and-bearing readings.

- ``slide`` (:class:`SlideDispersion`): F projected on the payload's tangent, sliding in contact.
- ``step`` (:class:`StepDispersion`, the paper's reading): face F, take a bounded step, come back to the payload.
- ``continuous`` (:class:`ContinuousDispersion`, the paper's future work): the slide from first contact to the
  end, without READY's wait, wall-follow excursions or cycles.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from swarm_core import footbot
from swarm_core.sensors.range_and_bearing import BEACON, Reading

from ..states import State
from .behaviour import Behaviour
from .motion import along, tangent
from .perception import MIN_RANGE, P, Percept, wrap


@dataclass
class DispersionParams:
    loops: int = P(2, "N: wall-follow excursions; the (N+1)-th dispersion ends in DONE (or REFINE)")
    refine: bool = P(False, "beyond the paper: decentralized refinement of the support centroid after the loops")
    a: float = P(1.0, "Eq. 1 robot-robot repulsion gain")
    b: float = P(0.0, "Eq. 1 payload-beacon repulsion gain; its default is the dispersion's (DISPERSIONS; "
                      "docs/controller.md)")
    dispersion: str = P("slide", "how a robot moves under Eq. 1: 'step' (the paper's reading: face F, take a bounded "
                                 "step, come back to the payload), 'slide' (F projected on the payload's tangent, "
                                 "sliding in contact) or 'continuous' (the slide from first contact to the end, no "
                                 "stops: the paper's future work)")
    disperse_time: float = P(10.0, "t_d [s] (paper: 10 s)")
    disperse_max_speed: float = P(0.10, "[m/s] speed = max * tanh(|F_t| / force_scale)")
    force_scale: float = P(1.0, "tangential force that gives 76 % of the top speed")
    force_deadband: float = P(0.05, "tangential force below which the robot stays put")
    force_release: float = P(0.5, "a moving robot stops below force_release * force_deadband (hysteresis)")
    step_time: float = P(2.0, "slide: the 'another step along the repulsion force' [s]")
    # adaptation (issue #16): the swarm changed
    adapt: bool = P(False, "in DONE, re-disperse when the set of robots this one hears changed (one fell silent "
                           "for peer_timeout, or a newcomer appeared); off by default: measured, it helps after a "
                           "removal and hurts beside a stopped robot (docs/controller.md)")


WHEELS_TURN_RATE = 2 * footbot.MAX_WHEEL_SPEED / footbot.WHEEL_SEPARATION   # the fastest turn in place [rad/s]


@dataclass
class StepParams:
    step_length: float = P(0.05, "step: the longest step [m] (the cap of step_gain * |F|)")
    step_gain: float = P(0.005, "step: step length per unit of |F| [m]")
    step_speed: float = P(0.10, "step: driving speed of a step [m/s]")
    face_tolerance: float = P(0.15, "step: a step starts once F is this close to the front [rad]")
    step_timeout: float = P(5.0, "step: the longest STEP state (turn, then the one step) [s]")
    step_return: float = P(0.5, "step: after a step, a robot whose highest proximity reading is below this goes back "
                                "to the payload before the next one (0.5 = contact_threshold: after every step; "
                                "0: only once it no longer sees the payload)")
    step_turn_rate: float = P(round(WHEELS_TURN_RATE, 3), "step: top turn rate when facing F [rad/s] (default: "
                                                          "the wheels' limit, 2 x 0.30 m/s over the 0.14 m axle)")
    step_turn_gain: float = P(10.0, "step: turn rate per radian still to turn when facing F [1/s] (10: the rest "
                                    "of the turn in one 10 Hz tick, up to step_turn_rate)")
    step_orient: bool = P(False, "step: before Eq. 2's wall-follow, face along the payload the way F pushes, so "
                                "the wall-follow goes that way (off: it goes the way the proximity sums say)")


def repulsion(rab: Sequence[Reading], a: float, b: float) -> tuple[float, float]:
    """Eq. 1 in the robot's frame: b/d_ip^2 away from the beacon plus a/d_ij^2 away from every robot heard."""
    fx = fy = 0.0
    for r in rab:
        if r.range <= MIN_RANGE:
            continue
        gain = b if r.sender == BEACON else a
        k = gain / (r.range * r.range)
        fx -= k * math.cos(r.bearing)
        fy -= k * math.sin(r.bearing)
    return fx, fy


def away_from(p, peers, surface) -> tuple[int, float]:
    """Eq. 1 from ``peers`` alone (no beacon) along the payload's tangent: the way it pushes (+1 ccw, -1 cw, 0
    inside ``force_deadband``) and its size (READY's make-room, REFINE's room for outsiders)."""
    f_t = along(surface, *repulsion(peers, p.a, 0.0))
    if abs(f_t) < p.force_deadband:
        return 0, abs(f_t)
    return (1 if f_t > 0 else -1), abs(f_t)


class SlideDispersion(Behaviour):
    """DISPERSE for t_d and STEP for step_time slide along the payload under Eq. 1's tangential part; DONE waits
    (and, with ``adapt``, disperses again when the swarm changed)."""
    NAME = "dispersion"
    HANDLERS = {State.DISPERSE: "on_disperse", State.STEP: "on_disperse", State.DONE: "on_done"}

    def on_disperse(self, v: Percept):
        """DISPERSE (t_d) and STEP (step_time): the repulsion; then WALL_FOLLOW, the next cycle, or the end."""
        c, p = self.c, self.c.p
        last = c.state == State.STEP
        if v.elapsed >= (p.step_time if last else p.disperse_time):
            if last:
                return self.end_loop(v.t)
            if c.cycle >= p.loops:      # the last dispersion ends the run
                c.enter(State.REFINE if p.refine else State.DONE, v.t)
                return 0.0, 0.0
            c.enter(State.WALL_FOLLOW, v.t)
        return self.disperse(v.beacon, v.robots, v.rays, v.surface)

    def disperse(self, beacon, robots, rays, surface) -> tuple[float, float]:
        """Eq. 1 projected on the payload's tangent: slide the way the repulsion pushes, staying in contact."""
        c, p = self.c, self.c.p
        if surface is None:
            return c.approach.approach(beacon, robots)
        f_t = along(surface, *repulsion(list(robots) + ([beacon] if beacon else []), p.a, p.b))
        if abs(f_t) < p.force_deadband * (p.force_release if c.side else 1.0):   # hysteresis
            c.side = 0
            return 0.0, 0.0
        c.side = 1 if f_t > 0 else -1
        speed = p.disperse_max_speed * math.tanh(abs(f_t) / p.force_scale)
        return c.motion.slide(c.side, speed, rays, surface)

    def end_loop(self, t):
        """After STEP: the next cycle starts with APPROACH (slide: usually in contact already, so READY at once) or,
        for the step dispersion, as the paper says, "with the alignment and approach states"."""
        c = self.c
        c.cycle += 1
        c.ready = False
        c.enter(State.ALIGN if c.p.dispersion == "step" else State.APPROACH, t)
        return 0.0, 0.0

    def on_done(self, v: Percept):
        """Stopped in contact; with ``adapt``, a change in who is heard (a peer silent for ``peer_timeout``, or a
        newcomer) starts one more dispersion, so the survivors or the grown swarm spread again."""
        c = self.c
        if c.p.adapt and c.roster is not None and frozenset(c.peers.live(v.t)) != c.roster:
            c.enter(State.DISPERSE, v.t)
            return c.handler(State.DISPERSE)(v._replace(elapsed=0.0))
        return 0.0, 0.0


class StepDispersion(SlideDispersion):
    """The paper's reading: in DISPERSE, for t_d, face F_i, take a bounded step, come back to the payload, repeat;
    STEP is "another step in the direction of the repulsion force"."""
    HANDLERS = {**SlideDispersion.HANDLERS, State.DISPERSE: "on_step_disperse", State.STEP: "on_step"}

    def __init__(self, controller):
        super().__init__(controller)
        self.phase = "face"       # "face" F, "go" (the step), "back" to the payload
        self._go_until = 0.0      # sim time the current step ends

    def entered(self, state, t: float) -> None:
        self.phase = "face"

    def on_step_disperse(self, v: Percept):
        """DISPERSE, the paper's reading: for t_d, face F_i, take a bounded step, come back to the payload, repeat;
        then (back in contact) WALL_FOLLOW, or the end after the last loop."""
        c, p = self.c, self.c.p
        if v.elapsed >= p.disperse_time:
            if v.p_max < p.contact_threshold:      # t_d is over: back to the payload first, then the next state
                self.phase = "back"
                return c.approach.approach(v.beacon, v.robots)
            if c.cycle >= p.loops:
                c.enter(State.REFINE if p.refine else State.DONE, v.t)
                return 0.0, 0.0
            if p.step_orient and self.phase != "oriented":
                turn = self._orient(v)
                if turn is not None:
                    return turn
            c.enter(State.WALL_FOLLOW, v.t)
            return c.wall_follow.wall_follow(v.rays, v.beacon)
        if self.phase == "back":
            if v.p_max < max(p.step_return, 1e-9):
                return c.approach.approach(v.beacon, v.robots)
            self.phase = "face"
        return self._step_move(v)

    def on_step(self, v: Percept):
        """STEP, the paper's reading: "another step in the direction of the repulsion force" (one step, at most
        ``step_timeout``), then the next loop from ALIGN."""
        if self.phase == "back" or v.elapsed >= self.c.p.step_timeout:
            return self.end_loop(v.t)
        return self._step_move(v)

    def step_force(self, v: Percept) -> tuple[float, float]:
        """F_i of Eq. 1 (base_link) as the step uses it: in contact, the part pointing into the payload is dropped
        (a robot cannot step into it)."""
        c = self.c
        fx, fy = repulsion(list(v.robots) + ([v.beacon] if v.beacon else []), c.p.a, c.p.b)
        if v.surface is not None and c.contact:
            nx, ny = math.cos(v.surface), math.sin(v.surface)
            inward = fx * nx + fy * ny
            if inward > 0:
                fx, fy = fx - inward * nx, fy - inward * ny
        return fx, fy

    def _orient(self, v: Percept):
        """Before Eq. 2: turn in place to face along the payload the way F's tangential part pushes; -> the turn,
        or None once facing it (or when F is too weak to say which way)."""
        p = self.c.p
        if v.surface is not None:
            f_t = along(v.surface, *self.step_force(v))
            if abs(f_t) >= p.force_deadband:
                error = wrap(tangent(v.surface, 1 if f_t > 0 else -1))
                if abs(error) > p.face_tolerance:
                    return self.turn(error)
        self.phase = "oriented"
        return None

    def turn(self, heading: float) -> tuple[float, float]:
        """Turn in place towards ``heading`` (base_link): the rest of the angle in about one tick, at most
        step_turn_rate."""
        p = self.c.p
        return footbot.twist_to_wheels(0.0, max(-p.step_turn_rate, min(p.step_turn_rate, p.step_turn_gain * heading)))

    def step_length(self, force: float) -> float:
        """The length of a step under a force of magnitude ``force``: step_gain * |F|, at most step_length."""
        return min(self.c.p.step_length, self.c.p.step_gain * force)

    def _step_move(self, v: Percept) -> tuple[float, float]:
        """Phases "face" (turn in place towards F) and "go" (drive straight for the step's length); "back" next."""
        c, p = self.c, self.c.p
        if self.phase == "go":
            if v.t >= self._go_until - 1e-9 or c.motion.blocked(v.robots, 0.0):
                self.phase = "back"
                return 0.0, 0.0
            return footbot.twist_to_wheels(p.step_speed, 0.0)
        fx, fy = self.step_force(v)
        force = math.hypot(fx, fy)
        if force < p.force_deadband:           # nothing pushes: no step
            self.phase = "back"
            return 0.0, 0.0
        heading = math.atan2(fy, fx)
        if abs(heading) > p.face_tolerance:
            return self.turn(heading)
        self.phase = "go"
        self._go_until = v.t + self.step_length(force) / p.step_speed
        return footbot.twist_to_wheels(p.step_speed, 0.0)


class ContinuousDispersion(SlideDispersion):
    """The continuous method the paper names as future work ("continuous instead of a step-wise method ... the
    robots can test out multiple configurations continuously instead of stopping and rearranging"): the slide
    without its stops. A robot starts sliding under Eq. 1 as soon as it touches the payload (no wait in READY) and
    keeps doing so for the whole run: no wall-follow excursions, no further cycles, no DONE; it rests while the
    tangential force is inside the deadband and moves again when a newcomer or a departure changes it."""
    HANDLERS = {**SlideDispersion.HANDLERS, State.DISPERSE: "on_continuous"}

    def on_continuous(self, v: Percept):
        return self.disperse(v.beacon, v.robots, v.rays, v.surface)


@dataclass(frozen=True)
class Dispersion:
    """A reading of Eq. 1 (``dispersion``): the family that runs it and the parameters it changes from their
    defaults (under a method's own and any explicit setting)."""
    family: type
    params: dict = field(default_factory=dict)


DISPERSIONS: dict[str, Dispersion] = {
    "slide": Dispersion(SlideDispersion),
    # the paper's reading: b measured (docs/controller.md); READY robots wait still, as in the paper
    "step": Dispersion(StepDispersion, {"b": 0.3, "make_room_speed": 0.0}),
    "continuous": Dispersion(ContinuousDispersion, {"ready_timeout": 0.0}),   # no wait for the others
}
