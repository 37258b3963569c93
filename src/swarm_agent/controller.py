"""The paper's artificial-potential controller of one foot-bot, as a pure state machine.

``Controller.step(sensors) -> (left, right)`` wheel speeds in m/s. The controller sees only its own sensors: the
24-ray proximity ring and the range-and-bearing readings (other robots and the payload's CoM beacon, with the bytes
they broadcast). It never sees the ground truth.

States (the paper's Fig. 1, and two of this project's; :class:`~swarm_agent.states.State`):

ALIGN -> APPROACH -> READY -> DISPERSE -> WALL_FOLLOW -> STEP -> (APPROACH ... N loops) -> DONE
                                                                         \\-> REFINE (option ``refine``)
GOTO_SLOT -> HOLD [-> READY -> REFINE]            planned methods (``goal`` set; needs the positioning sensor)

Each state is one handler in :attr:`Controller.HANDLERS` (state -> method name); a handler gets this tick's
:class:`Percept` and returns the wheel speeds. A new behaviour is a subclass that adds or replaces handlers, registered
as a method in :mod:`swarm_agent.methods`.

Eq. 1 (repulsion): ``F_i = b / d_ip^2 * v_pi + sum_j a / d_ij^2 * v_ji`` with ``v_pi`` the unit vector from the
payload beacon to robot i and ``v_ji`` from robot j to robot i, all from range-and-bearing readings.
Eq. 2 (wall following, ARGoS cm/s): outer wheel ``v_o``, inner wheel ``v_i = c_t * (p_s - o) + 1``; the inside is
the side with the larger summed proximity, ``p_s`` the highest reading.

Design choices where the paper is silent are the defaults of :class:`Params`, explained in docs/controller.md.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, fields, replace
from typing import NamedTuple

from swarm_core import footbot
from swarm_core.sensors.range_and_bearing import BEACON, Reading
from swarm_core.units import cm_s_to_m_s

from . import protocol
from .relay import Relay, world_position
from .states import State

__all__ = ["BEACON", "Controller", "Params", "Percept", "Reading", "Sensors", "State", "repulsion",
           "wall_follow_wheels"]
_MIN_RANGE = 1e-6          # readings closer than this carry no direction (numerical guard, not a tunable)


@dataclass
class Sensors:
    t: float                                  # sim time of the tick [s]
    proximity: Sequence[float]                # 24 ARGoS readings in [0, 1], ray i at footbot.PROXIMITY_ANGLES[i]
    rab: Sequence[Reading]                    # this tick's range-and-bearing readings
    pose: tuple | None = None                 # (x, y, yaw) from the positioning sensor, planned methods only


def P(default, description: str):
    """A :class:`Params` field with its description (the agent node's ROS parameter descriptor)."""
    return field(default=default, metadata={"description": description})


@dataclass
class Params:
    """Every constant of the controller. Paper values where it gives them; see docs/controller.md for the rest."""
    swarm_size: int = P(0, "robots to wait for in READY (0 = every robot heard)")
    loops: int = P(2, "N: wall-follow excursions; the (N+1)-th dispersion ends in DONE (or REFINE)")
    refine: bool = P(False, "beyond the paper: decentralized refinement of the support centroid after the loops")
    # approach
    approach_speed: float = P(0.10, "[m/s] approach speed")
    turn_gain: float = P(2.0, "[rad/s per rad] heading controller gain")
    turn_max_rate: float = P(1.5, "[rad/s] top turn rate when turning in place")
    drive_max_rate: float = P(2.0, "[rad/s] top turn rate while driving")
    search_turn: float = P(1.0, "[rad] heading error used to turn in place while no beacon is heard")
    align_tolerance: float = P(0.2, "[rad] ALIGN ends when the beacon is this close to the front")
    contact_threshold: float = P(0.5, "proximity reading that counts as touching (0.5 = 2 cm from the rim)")
    contact_release: float = P(0.25, "touching ends below this reading (about 4 cm): hysteresis, so that a robot "
                                     "rounding a corner does not flicker in and out of the others' estimate")
    robot_ray_margin: float = P(0.15, "[rad] a proximity ray this close to a heard robot's disc sees that robot, "
                                      "not the payload")
    robot_ray_reach: float = P(0.03, "[m] beyond 2R + the proximity range, a heard robot masks no ray")
    avoid_range: float = P(0.25, "[m] rim-to-rim distance below which a robot ahead pushes an approaching one aside")
    avoid_weight: float = P(2.0, "weight of the push aside at contact (falls off quadratically to avoid_range)")
    avoid_push: float = P(0.5, "share of the push that points away from the robot ahead (the rest goes round it)")
    detour: bool = P(False, "approach: head straight for the beacon (no avoidance at a distance: its push back "
                            "held robots still behind a row); a robot whose way in a touching body (a robot, a "
                            "ghost) blocks goes through a gap wide enough for it, else round the crowd's edge on "
                            "the side with fewer robots heard, until the way in is free (docs/controller.md)")
    detour_gap: float = P(0.03, "[m] detour: a body this close (rim to rim) whose disc lies across the straight way "
                                "in blocks it")
    detour_keep: float = P(0.01, "[m] detour: rim-to-rim gap kept to the body followed")
    # Eq. 1 (repulsion), in m^2-scaled units
    a: float = P(1.0, "Eq. 1 robot-robot repulsion gain")
    b: float = P(0.0, "Eq. 1 payload-beacon repulsion gain; its default is the dispersion's (DISPERSIONS; "
                      "docs/controller.md)")
    dispersion: str = P("slide", "how a robot moves under Eq. 1: 'step' (the paper's reading: face F, take a bounded "
                                 "step, come back to the payload) or 'slide' (F projected on the payload's tangent, "
                                 "sliding in contact)")
    disperse_time: float = P(10.0, "t_d [s] (paper: 10 s)")
    disperse_max_speed: float = P(0.10, "[m/s] speed = max * tanh(|F_t| / force_scale)")
    force_scale: float = P(1.0, "tangential force that gives 76 % of the top speed")
    force_deadband: float = P(0.05, "tangential force below which the robot stays put")
    force_release: float = P(0.5, "a moving robot stops below force_release * force_deadband (hysteresis)")
    # Eq. 2 (wall following), ARGoS units
    outer_speed_cm_s: float = P(3.0, "Eq. 2 v_o [cm/s] (paper: 3 cm/s)")
    inner_base_cm_s: float = P(1.0, "the '+1' of Eq. 2 [cm/s]")
    turning_coefficient: float = P(15.0, "Eq. 2 c_t [cm/s per unit of reading]")
    offset: float = P(0.7, "Eq. 2 o, desired highest reading (0.7 = 1.4 cm from the payload)")
    wall_follow_time: float = P(3.0, "t_f [s]")
    slide_gap: float = P(0.005, "[m] rim-to-payload gap kept while sliding (DISPERSE, STEP, REFINE, READY)")
    slide_gap_gain: float = P(20.0, "[rad/m] heading bend per metre of gap error")
    slide_max_bend: float = P(0.5, "[rad] largest heading bend towards or away from the payload")
    slide_turn_first: float = P(0.7, "[rad] sliding: a larger heading error turns in place first")
    step_time: float = P(2.0, "slide: the 'another step along the repulsion force' [s]")
    # the step dispersion (dispersion = 'step')
    step_length: float = P(0.05, "step: the longest step [m] (the cap of step_gain * |F|)")
    step_gain: float = P(0.005, "step: step length per unit of |F| [m]")
    step_speed: float = P(0.10, "step: driving speed of a step [m/s]")
    face_tolerance: float = P(0.15, "step: a step starts once F is this close to the front [rad]")
    step_timeout: float = P(5.0, "step: the longest STEP state (turn, then the one step) [s]")
    step_return: float = P(0.5, "step: after a step, a robot whose highest proximity reading is below this goes back "
                                "to the payload before the next one (0.5 = contact_threshold: after every step; "
                                "0: only once it no longer sees the payload)")
    step_turn_rate: float = P(3.0, "step: top turn rate when facing F [rad/s]")
    blocked_gap: float = P(0.02, "[m] a robot closer than this (rim to rim) right ahead blocks the way")
    blocked_angle: float = P(math.pi / 3, "[rad] half-width of 'right ahead' for blocked_gap")
    # adaptation (issue #16): the swarm changed
    adapt: bool = P(False, "in DONE, re-disperse when the set of robots this one hears changed (one fell silent "
                           "for peer_timeout, or a newcomer appeared); off by default: measured, it helps after a "
                           "removal and hurts beside a stopped robot (docs/controller.md)")
    ghosts: bool = P(False, "remember where each peer was last heard (world frame, from the positioning sensor); a "
                            "peer silent for peer_timeout whose body the proximity ring still sees there is a dead "
                            "weight: its rays are not payload and it blocks the way; one no longer seen is "
                            "forgotten (needs the positioning sensor; docs/controller.md)")
    relay: bool = P(False, "broadcast its own world position and relay where the robots it knows of are (a few per "
                           "tick, with the age of that knowledge), and count the carriers it cannot hear in its "
                           "centroid estimate (needs the positioning sensor; for payloads wider than the 3 m "
                           "range-and-bearing)")
    relay_age: float = P(6.0, "[s] relayed knowledge older than this is not counted (a silent robot drops out)")
    ghost_tolerance: float = P(0.02, "[m] a ray that should hit a ghost's body but reads this much further (or "
                                     "nothing) means the body is gone (the robot was taken away): it is forgotten")
    ghost_track: float = P(0.05, "[m] a ghost whose rays read up to this much further is moved out by that much (a "
                                 "dead body pushed away), not forgotten")
    # the defence against malicious agents (issue #16): claims checked against what this robot senses
    distrust: bool = P(True, "distrust a peer whose motion, seen through this robot's own sensors (range-and-bearing "
                             "and the positioning sensor), no honest agent would show: faster than honest_speed, "
                             "or faster than still_speed while announcing DONE or HOLD; it is no longer waited "
                             "for, and no longer counted in the centroid estimate (after the first kind) or only "
                             "while it stands still (after the second) (needs the positioning sensor)")
    honest_speed: float = P(0.15, "[m/s] no honest agent drives faster than this (its fastest: 0.10) over a "
                                  "distrust_window")
    still_speed: float = P(0.05, "[m/s] a peer announcing DONE or HOLD moves slower than this over a "
                                 "distrust_window")
    distrust_window: float = P(3.0, "[s] the window over which a peer's speed is measured (long enough that "
                                     "noisy readings do not make a still peer look fast: 1 s did, docs/controller.md)")
    replan: bool = P(False, "planned methods: when the robots heard change (a peer of the plan silent for "
                            "peer_timeout, or a robot not in it heard), ask for a plan for the ones heard and go to "
                            "the new slot (the agent node asks /plan_grasp; every survivor computes the same "
                            "assignment)")
    replan_delay: float = P(10.0, "[s] a re-plan's slots take effect this long after the robots heard changed: the "
                                 "same tick for every survivor however long the planner takes (that tick waits up "
                                 "to 3 s wall for a late answer), so a run stays deterministic")
    hold_timeout: float = P(30.0, "[s] hybrid: longest wait in HOLD for the others to hold their slots (a robot "
                                  "that never gets there must not block the rest)")
    # a malicious agent (issue #16): the attack is a property of its controller
    attack: str = P("", "'' (honest) | lie (announces ready and contact, and DONE, whatever is true) | push (once in "
                        "contact, drives into the payload at full speed) | drag (once in contact, drives along it at "
                        "full speed)")
    # READY
    peer_timeout: float = P(2.0, "[s] a robot not heard for this long is no longer waited for")
    ready_timeout: float = P(30.0, "[s] longest wait in READY (a robot that cannot reach the payload must not block)")
    make_room_speed: float = P(0.05, "[m/s] top speed of READY robots making room for peers not yet ready")
    # refinement (beyond the paper)
    refine_gain: float = P(1.0, "tangential speed per metre of centroid error along the tangent [1/s]")
    refine_max_speed: float = P(0.03, "[m/s] top refinement speed")
    refine_min_speed: float = P(0.004, "[m/s] slowest refinement speed outside the dead band")
    refine_deadband: float = P(0.0015, "[m] centroid error (along the tangent) below which the robot stays put")
    explore_error: float = P(0.005, "[m] estimated error above which a robot with no gradient to follow (a local "
                                    "minimum: the error is normal to its side) explores along the payload")
    explore_after: float = P(5.0, "[s] without the estimated error falling by explore_progress, before exploring")
    explore_progress: float = P(0.001, "[m] fall of the estimated error that counts as progress")
    explore_time: float = P(12.0, "[s] longest exploration along the payload (far enough to round a corner)")
    explore_min_time: float = P(1.0, "[s] shortest exploration before a descent can end it")
    explore_downhill: float = P(2.0, "an exploration ends when going on reduces the error by this many dead bands")
    explore_give_up: float = P(2.0, "an exploration gives up when the error exceeds this factor of its start ...")
    explore_give_up_margin: float = P(0.005, "[m] ... plus this margin")
    refine_room: float = P(0.0, "[m] REFINE: a carrier slides away (at make_room_speed) from a live peer out of "
                                "contact whose rim is closer than this to its own (a robot looking for a place on "
                                "a full outline; 0 = never)")
    refine_push: bool = P(False, "REFINE: a robot that the gradient sends along the payload but a neighbour blocks "
                                 "says so in its broadcast; the neighbour ahead, if its own gradient does not send "
                                 "it the other way (whatever it does when the push makes room for a robot out of "
                                 "reach), makes way and says so in turn when it is blocked itself: a packed row "
                                 "shifts as a whole (docs/controller.md)")
    close_in_speed: float = P(0.03, "[m/s] REFINE out of contact (pushed off, or wedged beside a dead body): speed "
                                    "back to the payload, or along it to a free place when a body is in the way")
    # planned methods
    goal: tuple = P((), "(x, y) world-frame slot for GOTO_SLOT; empty = potential methods")
    goal_tolerance: float = P(0.004, "[m] a slot is reached within this distance")
    goal_speed_gain: float = P(0.6, "[1/s] final approach to the slot: speed = gain * distance + goal_min_speed")
    goal_min_speed: float = P(0.004, "[m/s] see goal_speed_gain")
    goal_turn_first: float = P(0.6, "[rad] on the way to a slot, a larger heading error turns in place first")
    lane_radius: float = P(0.0, "[m] radius round the CoM of the travel lane (0 = slot distance + lane_margin)")
    lane_margin: float = P(0.25, "[m] default lane radius beyond the slot's distance from the CoM")
    lane_join_angle: float = P(0.12, "[rad] farther round the CoM than this from the slot, travel along the lane")
    lane_carrot: float = P(0.35, "[rad] how far ahead round the lane the steering target is")
    lane_band: float = P(0.05, "[m] within this of the lane radius, the robot is on the lane")
    lane_spiral: float = P(0.15, "[m] inside the lane, the target is this much farther out")
    goto_avoid_range: float = P(0.15, "[m] on the way to a slot, a robot ahead closer than this (rim to rim) is avoided")
    goto_avoid_weight: float = P(1.5, "weight of that avoidance at contact")
    goto_avoid_until: float = P(0.05, "[m] no avoidance this close to the slot")
    hold_band: float = P(2.0, "HOLD corrects once the slot is farther than hold_band * goal_tolerance")
    hold_turn_min: float = P(0.01, "[m] HOLD turns in place only when farther than this")
    hold_gain: float = P(0.5, "[1/s] HOLD creep speed per metre of error")
    hold_max_speed: float = P(0.01, "[m/s] HOLD creep speed cap")
    hold_turn_scale: float = P(0.3, "HOLD heading gain as a share of turn_gain")
    hold_then_refine: bool = P(False, "hybrid: after every robot holds its slot, refine")

    @classmethod
    def from_dict(cls, d: dict) -> Params:
        names = {f.name for f in fields(cls)}
        unknown = set(d) - names
        if unknown:
            raise ValueError(f"unknown controller parameter(s): {', '.join(sorted(unknown))}")
        out = cls(**d)
        if out.attack not in ATTACKS:
            raise ValueError(f"unknown attack {out.attack!r}; choose one of {', '.join(a or repr(a) for a in ATTACKS)}")
        if out.dispersion not in DISPERSIONS:
            raise ValueError(f"unknown dispersion {out.dispersion!r}; choose one of {', '.join(DISPERSIONS)}")
        return out

    @classmethod
    def descriptions(cls) -> dict:
        return {f.name: f.metadata.get("description", "") for f in fields(cls)}


ATTACKS = ("", "lie", "push", "drag")

# dispersion -> the Params it changes from their defaults (applied under a method's own and any explicit setting)
DISPERSIONS: dict[str, dict] = {
    "slide": {},
    "step": {"b": 0.3},      # measured: the best b > 0 over the 12 cases (docs/controller.md)
}


@dataclass
class Peer:
    heard: float
    range: float
    bearing: float
    data: protocol.PeerData | None


class Percept(NamedTuple):
    """What one tick's sensors say, as the state handlers use it."""
    sensors: Sensors
    beacon: Reading | None        # the CoM beacon's reading, if heard
    robots: list                  # the other robots' readings
    rays: list                    # (angle, reading) of the proximity rays that see the payload
    p_max: float                  # highest of those readings (0 = none)
    surface: float | None         # direction of the payload surface in base_link [rad]
    elapsed: float                # seconds in the current state
    ghosts: tuple = ()            # readings of the remembered silent bodies (``ghosts``), in base_link

    @property
    def t(self) -> float:
        return self.sensors.t


def wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def repulsion(rab: Sequence[Reading], a: float, b: float) -> tuple[float, float]:
    """Eq. 1 in the robot's frame: b/d_ip^2 away from the beacon plus a/d_ij^2 away from every robot heard."""
    fx = fy = 0.0
    for r in rab:
        if r.range <= _MIN_RANGE:
            continue
        gain = b if r.sender == BEACON else a
        k = gain / (r.range * r.range)
        fx -= k * math.cos(r.bearing)
        fy -= k * math.sin(r.bearing)
    return fx, fy


def wall_follow_wheels(inside_left: bool, p_s: float, outer_cm_s: float, inner_base_cm_s: float, c_t: float,
                       offset: float, scale: float = 1.0) -> tuple[float, float]:
    """Eq. 2: outer wheel v_o, inner wheel c_t * (p_s - o) + 1 (cm/s), both scaled by ``scale``; -> (left, right) m/s."""
    outer = cm_s_to_m_s(outer_cm_s) * scale
    inner = cm_s_to_m_s(c_t * (p_s - offset) + inner_base_cm_s) * scale
    return (inner, outer) if inside_left else (outer, inner)


class Controller:
    # state -> handler method name; a subclass extends or replaces entries
    HANDLERS = {
        State.ALIGN: "_on_align",
        State.APPROACH: "_on_approach",
        State.READY: "_on_ready",
        State.DISPERSE: "_on_disperse",
        State.WALL_FOLLOW: "_on_wall_follow",
        State.STEP: "_on_disperse",
        State.REFINE: "_on_refine",
        State.DONE: "_on_done",
        State.GOTO_SLOT: "_on_goto_slot",
        State.HOLD: "_on_hold",
        State.FAILED: "_on_stopped",
    }
    # dispersion 'step' (the paper's reading) replaces these entries
    STEP_HANDLERS = {
        State.DISPERSE: "_on_step_disperse",
        State.STEP: "_on_step",
    }

    def __init__(self, name: str, params: Params | None = None):
        self.name = name
        self.p = params or Params()
        self.state = State.GOTO_SLOT if self.p.goal else State.ALIGN
        self.cycle = 0
        self.ready = False
        self.since = None          # sim time the current state began
        self.ready_since = 0.0
        self.peers: dict[str, Peer] = {}
        self.contact = False
        self.com_error_estimate = float("nan")
        self._side = 0             # current travel direction along the payload: +1 ccw, -1 cw, 0 none
        self._progress = None      # REFINE: (lowest estimated error, sim time it was reached)
        self._explore_since = None  # REFINE: sim time the current exploration began
        self._explore_dir = 1       # REFINE: direction of the next exploration (+1 ccw, -1 cw)
        self._explore_from = 0.0    # REFINE: estimated error when the current exploration began
        self._phase = "face"       # step dispersion: "face" F, "go" (the step), "back" to the payload
        self._go_until = 0.0       # step dispersion: sim time the current step ends
        self.ghosts: dict[str, tuple] = {}     # ``ghosts``: silent peers' bodies (world x, y) still seen there
        self._last_seen: dict[str, tuple] = {}  # ``ghosts``: where each peer was last heard (world x, y)
        self._ghost_now: tuple = ()            # this tick's readings of self.ghosts (for _blocked)
        self._close_in_side = 0                # REFINE out of contact: the way along the payload last taken
        self._push = 0                         # ``refine_push``: the way this robot is blocked from sliding
        self._room = False                     # REFINE out of reach with a body in the way in (broadcast)
        self._for_room = False                 # ``refine_push``: the push makes room for such a robot (broadcast)
        self._detour_side = 0                  # ``detour``: +1 round the crowd to the left of the way in, -1 right
        self.relay = Relay(name, self.p.relay_age) if self.p.relay else None   # ``relay``: every robot's place
        self._pose = None                      # this tick's pose (positioning sensor), if any
        self._now = 0.0                        # this tick's sim time
        self._period = 0.1                     # the control period, from the input stamps (relay ages)
        self.distrusted: set[str] = set()      # ``distrust``: peers whose motion no honest agent would show
        self._anchor: dict[str, tuple] = {}     # ``distrust``: name -> (t, x, y, still all along) of the window
        self.rogue: set[str] = set()           # ``distrust``: peers seen driving faster than any honest agent
        self._moving: dict[str, bool] = {}      # ``distrust``: faster than still_speed over the last window
        self.plan_roster: frozenset | None = None   # ``replan``: the robots the current plan is for
        self.replan_request: tuple | None = None    # ``replan``: the robots heard, once they differ from the plan's
        self.replan_at = math.inf                    # ``replan``: sim time the requested plan takes effect
        self.roster: frozenset | None = None   # DONE: the live peers when it began (adaptation)
        self.transitions: list[tuple[float, str]] = []
        table = {**self.HANDLERS, **(self.STEP_HANDLERS if self.p.dispersion == "step" else {})}
        self._handlers = {State(s): getattr(self, h) for s, h in table.items()}

    # ---- perception -------------------------------------------------------------------------------------------
    def _payload_rays(self, proximity, rab) -> list[tuple[float, float]]:
        """(angle, reading) of the rays that see the payload: hits not explained by a nearby robot (RAB)."""
        reach = 2 * footbot.RADIUS + footbot.PROXIMITY_RANGE + self.p.robot_ray_reach
        robots = [(r.bearing, math.asin(min(1.0, footbot.RADIUS / max(r.range, _MIN_RANGE))) + self.p.robot_ray_margin)
                  for r in rab if r.sender != BEACON and r.range < reach]
        out = []
        for ang, val in zip(footbot.PROXIMITY_ANGLES, proximity):
            if val <= 0.0:
                continue
            if any(abs(wrap(ang - b)) < half for b, half in robots):
                continue
            out.append((ang, val))
        return out

    @staticmethod
    def _direction(rays) -> float | None:
        """Direction of the payload surface (angle in base_link) from the rays that see it."""
        if not rays:
            return None
        sx = sum(v * v * math.cos(a) for a, v in rays)
        sy = sum(v * v * math.sin(a) for a, v in rays)
        return math.atan2(sy, sx)

    def _update_peers(self, s: Sensors) -> tuple[Reading | None, list[Reading]]:
        beacon, robots = None, []
        for r in s.rab:
            if r.sender == BEACON:
                beacon = r
            else:
                robots.append(r)
                self.peers[r.sender] = Peer(s.t, r.range, r.bearing, protocol.decode(bytes(r.data[:4])))
        return beacon, robots

    def _track_ghosts(self, s: Sensors, robots) -> tuple:
        """``ghosts``: remember where every peer was last heard; a peer silent for ``peer_timeout`` becomes a ghost
        at that place, kept while the proximity ring agrees with a body there (a stopped robot) and forgotten as
        soon as a ray that should hit it sees further (a removed robot; :meth:`_ghost_fit`). -> this tick's
        readings of the ghosts (sender ``~name``, no data)."""
        if s.pose is None:
            return ()
        x, y, yaw = s.pose
        for r in robots:
            self._last_seen[r.sender] = world_position(s.pose, r)
            self.ghosts.pop(r.sender, None)
        for name, peer in self.peers.items():
            # (``relay``: a peer out of this robot's range that others still hear and relay is alive, not a body)
            if self.relay is not None and self.relay.alive(name, s.t, self.p.peer_timeout):
                self.ghosts.pop(name, None)
            elif name not in self.ghosts and name in self._last_seen and s.t - peer.heard > self.p.peer_timeout:
                self.ghosts[name] = self._last_seen[name]
        out = []
        for name, (gx, gy) in list(self.ghosts.items()):
            d = math.hypot(gx - x, gy - y)
            b = wrap(math.atan2(gy - y, gx - x) - yaw)
            d = self._ghost_fit(d, b, s.proximity)
            if d is None:
                del self.ghosts[name], self._last_seen[name]
                continue
            self.ghosts[name] = (x + d * math.cos(yaw + b), y + d * math.sin(yaw + b))
            out.append(Reading("~" + name, d, b))
        return tuple(out)

    def _ghost_rays(self, d: float, b: float, proximity) -> list[tuple[float, float]]:
        """(expected, measured) rim distances of the rays that should hit a body of radius R at range ``d``,
        bearing ``b`` well within their range (measured: inf if the ray sees nothing)."""
        cx, cy = d * math.cos(b), d * math.sin(b)
        out = []
        for a, v in zip(footbot.PROXIMITY_ANGLES, proximity):
            ux, uy = math.cos(a), math.sin(a)
            ox, oy = cx - footbot.RADIUS * ux, cy - footbot.RADIUS * uy       # body centre from the ray's origin
            along = ox * ux + oy * uy
            off2 = ox * ox + oy * oy - along * along
            if along <= 0.0 or off2 >= footbot.RADIUS ** 2:
                continue
            hit = max(0.0, along - math.sqrt(footbot.RADIUS ** 2 - off2))
            if hit + self.p.ghost_tolerance < footbot.PROXIMITY_RANGE:
                out.append((hit, footbot.proximity_distance(v)))
        return out

    def _ghost_fit(self, d: float, b: float, proximity) -> float | None:
        """A ghost's range checked against the proximity ring: None if the ring says the body is not there (more
        than half of the rays that should hit it read ``ghost_tolerance`` further or nothing: the robot was taken
        away; a place that would overlap this robot is checked at touching range); else the range, moved out by
        what the rays say (up to
        ``ghost_track``: a dead body pushed away). A body out of the ring's reach is kept as it is."""
        # a remembered place that overlaps this robot is off by the noise of the last reading, or the body was
        # pushed: it is checked where it would touch this robot (the rays forget it if nothing is there)
        d = max(d, 2 * footbot.RADIUS)
        rays = self._ghost_rays(d, b, proximity)
        if not rays:
            return d
        seen = sorted(m - hit for hit, m in rays if math.isfinite(m))
        if seen:
            shift = seen[len(seen) // 2]
            if 0.0 < shift <= self.p.ghost_track:
                d += shift
                rays = self._ghost_rays(d, b, proximity)
        farther = sum(m > hit + self.p.ghost_tolerance for hit, m in rays)
        return d if 2 * farther <= len(rays) else None

    def _check_claims(self, s: Sensors, robots) -> None:
        """``distrust``: measure each heard peer's speed over ``distrust_window`` (its world position from this
        robot's pose and its range-and-bearing reading) and distrust it for the rest of the run if no honest agent
        would move so: faster than ``honest_speed``, or faster than ``still_speed`` while announcing DONE or HOLD
        all along (a liar announcing DONE while it drives, a dragger). A distrusted peer is waited for no more; one
        that drove faster than ``honest_speed`` (a dragger) is never counted in the centroid estimate again, one
        that only lied about standing still is counted while it stands still (a liar that carries)."""
        if s.pose is None:
            return
        for r in robots:
            px, py = world_position(s.pose, r)
            data = self.peers[r.sender].data
            still = data is not None and data.state in (State.DONE, State.HOLD)
            t0, x0, y0, still0 = self._anchor.get(r.sender, (s.t, px, py, still))
            still0 = still0 and still
            if s.t - t0 >= self.p.distrust_window - 1e-9:
                v = math.hypot(px - x0, py - y0) / (s.t - t0)
                self._moving[r.sender] = v > self.p.still_speed
                if v > self.p.honest_speed:
                    self.rogue.add(r.sender)
                if v > self.p.honest_speed or (still0 and v > self.p.still_speed):
                    self.distrusted.add(r.sender)
                t0, x0, y0, still0 = s.t, px, py, still
            self._anchor[r.sender] = (t0, x0, y0, still0)

    def _check_roster(self, t: float) -> None:
        """``replan``: ask for a new plan (:attr:`replan_request`, the sorted names of the robots heard and this one)
        once a robot of the current plan, heard before, has been silent for ``peer_timeout``, or a robot not in the
        plan is heard; the answer is given with :meth:`set_plan` before the step of the first tick at or after
        :attr:`replan_at`. A robot of the plan never heard yet (one that is to join) changes nothing."""
        if self.plan_roster is None or self.replan_request is not None or not self.p.goal \
                or self.state == State.FAILED:
            return
        live = set(self.live_peers(t)) | {self.name}
        lost = any(n != self.name and n in self.peers and n not in live for n in self.plan_roster)
        if lost or not live <= self.plan_roster:
            self.replan_request = tuple(sorted(live))
            self.replan_at = t + self.p.replan_delay

    def set_plan(self, roster, goal, t: float) -> None:
        """The answer to :attr:`replan_request`: the plan is now for ``roster``; ``goal`` is this robot's new slot
        (None: planning failed, keep the old one). A new slot starts a new cycle at GOTO_SLOT."""
        self.replan_request, self.replan_at = None, math.inf
        self.plan_roster = frozenset(roster)
        if goal is None:
            return
        self.p = replace(self.p, goal=(float(goal[0]), float(goal[1])))
        self.cycle += 1
        self.ready = False
        self._explore_since, self._progress = None, None
        self._enter(State.GOTO_SLOT, t)

    def trusted_peers(self, t: float) -> dict[str, Peer]:
        """The live peers this robot believes (``distrust``): the ones it counts and waits for."""
        return {n: p for n, p in self.live_peers(t).items() if n not in self.distrusted}

    def live_peers(self, t: float) -> dict[str, Peer]:
        return {n: p for n, p in self.peers.items() if t - p.heard <= self.p.peer_timeout}

    # ---- state machine ----------------------------------------------------------------------------------------
    def _enter(self, state: State, t: float) -> None:
        if state != self.state or self.since is None:
            self.transitions.append((t, State(state).name))
        self.state = State(state)
        self.since = t
        self._phase = "face"
        if state == State.READY:
            self.ready = True
            self.ready_since = t
        if state == State.DONE:
            self.roster = frozenset(self.live_peers(t))

    def fail(self) -> None:
        """Stop for good (the node calls this when the controller raised)."""
        self.state = State.FAILED

    def broadcast(self) -> bytes:
        """What this robot puts in its range-and-bearing data this tick."""
        if self.p.attack == "lie":          # ready, touching and finished, always: peers wait for nobody and count it
            return protocol.encode(State.DONE, self.cycle, True, True)
        head = protocol.encode(self.state, self.cycle, self.ready, self.contact, self._push, self._room,
                               self._for_room)
        if self.relay is None or self._pose is None:
            return head
        return head + protocol.encode_relay(self._pose[:2], self.relay.entries(self._now, self._period))

    def step(self, s: Sensors) -> tuple[float, float]:
        """One control step: the wheel speeds (left, right) [m/s] for this tick."""
        self._period = s.t - self._now if s.t > self._now else self._period
        self._now = s.t
        if self.since is None:
            self._enter(self.state, s.t)
        beacon, robots = self._update_peers(s)
        self._pose = s.pose
        if self.relay is not None:
            self.relay.update(s.pose, s.t, robots, self.peers)
        self._ghost_now = self._track_ghosts(s, robots) if self.p.ghosts else ()
        if self.p.distrust:
            self._check_claims(s, robots)
        if self.p.replan:
            self._check_roster(s.t)
        rays = self._payload_rays(s.proximity, list(s.rab) + list(self._ghost_now))
        p_max = max((v for _, v in rays), default=0.0)
        self.contact = p_max >= (self.p.contact_release if self.contact else self.p.contact_threshold)
        surface = self._direction(rays)
        self.com_error_estimate = self._centroid_error(beacon, robots)[2] if beacon else float("nan")
        view = Percept(s, beacon, robots, rays, p_max, surface, s.t - self.since, self._ghost_now)
        self._push, self._room, self._for_room = 0, False, False
        wheels = self._handlers[self.state](view)
        if self.p.attack in ("push", "drag") and self.contact and surface is not None and self.state not in (
                State.ALIGN, State.APPROACH, State.FAILED):
            top = footbot.MAX_WHEEL_SPEED
            if self.p.attack == "push":     # into the payload
                return self._drive(surface, top)
            return self._drive(self._tangent(surface, 1), top)   # along it, counter-clockwise
        return wheels

    # ---- state handlers ---------------------------------------------------------------------------------------
    def _on_align(self, v: Percept):
        if v.beacon is None:
            return self._turn(self.p.search_turn)
        if abs(v.beacon.bearing) < self.p.align_tolerance:
            self._enter(State.APPROACH, v.t)
            return self._approach(v.beacon, v.robots)
        return self._turn(v.beacon.bearing)

    def _on_approach(self, v: Percept):
        if v.p_max >= self.p.contact_threshold:        # arrival needs the threshold itself (no hysteresis)
            self._enter(State.READY, v.t)
            return 0.0, 0.0
        return self._approach(v.beacon, v.robots)

    def _on_ready(self, v: Percept):
        if self._all_ready(v.t):
            self._enter(State.REFINE if self.p.hold_then_refine else State.DISPERSE, v.t)
            return 0.0, 0.0
        return self._make_room(v.robots, v.rays, v.surface, v.t)

    def _on_disperse(self, v: Percept):
        """DISPERSE (t_d) and STEP (step_time): the repulsion; then WALL_FOLLOW, the next cycle, or the end."""
        p = self.p
        last = self.state == State.STEP
        if v.elapsed >= (p.step_time if last else p.disperse_time):
            if last:
                return self._end_loop(v.t)
            if self.cycle >= p.loops:      # the last dispersion ends the run
                self._enter(State.REFINE if p.refine else State.DONE, v.t)
                return 0.0, 0.0
            self._enter(State.WALL_FOLLOW, v.t)
        return self._disperse(v.beacon, v.robots, v.rays, v.surface, v.t)

    def _on_wall_follow(self, v: Percept):
        if v.elapsed >= self.p.wall_follow_time:
            self._enter(State.STEP, v.t)
            return self._disperse(v.beacon, v.robots, v.rays, v.surface, v.t)
        return self._wall_follow(v.rays, v.beacon)

    def _on_refine(self, v: Percept):
        return self._refine(v.beacon, v.robots, v.rays, v.surface, v.t)

    def _on_goto_slot(self, v: Percept):
        return self._goto(v.sensors, v.beacon, v.robots)

    def _on_hold(self, v: Percept):
        if self.p.hold_then_refine and self._hold_done(v.t):
            self._enter(State.READY, v.t)
        return self._hold(v.sensors)

    def _on_stopped(self, v: Percept):
        return 0.0, 0.0

    def _on_done(self, v: Percept):
        """Stopped in contact; with ``adapt``, a change in who is heard (a peer silent for ``peer_timeout``, or a
        newcomer) starts one more dispersion, so the survivors or the grown swarm spread again."""
        if self.p.adapt and self.roster is not None and frozenset(self.live_peers(v.t)) != self.roster:
            self._enter(State.DISPERSE, v.t)
            return self._handlers[State.DISPERSE](v._replace(elapsed=0.0))
        return 0.0, 0.0

    def _end_loop(self, t):
        """After STEP: the next cycle starts with APPROACH (slide: usually in contact already, so READY at once) or,
        for the step dispersion, as the paper says, "with the alignment and approach states"."""
        self.cycle += 1
        self.ready = False
        self._enter(State.ALIGN if self.p.dispersion == "step" else State.APPROACH, t)
        return 0.0, 0.0

    def _on_step_disperse(self, v: Percept):
        """DISPERSE, the paper's reading: for t_d, face F_i, take a bounded step, come back to the payload, repeat;
        then (back in contact) WALL_FOLLOW, or the end after the last loop."""
        p = self.p
        if v.elapsed >= p.disperse_time:
            if v.p_max < p.contact_threshold:      # t_d is over: back to the payload first, then the next state
                self._phase = "back"
                return self._approach(v.beacon, v.robots)
            if self.cycle >= p.loops:
                self._enter(State.REFINE if p.refine else State.DONE, v.t)
                return 0.0, 0.0
            self._enter(State.WALL_FOLLOW, v.t)
            return self._wall_follow(v.rays, v.beacon)
        if self._phase == "back":
            if v.p_max < max(p.step_return, 1e-9):
                return self._approach(v.beacon, v.robots)
            self._phase = "face"
        return self._step_move(v)

    def _on_step(self, v: Percept):
        """STEP, the paper's reading: "another step in the direction of the repulsion force" (one step, at most
        ``step_timeout``), then the next loop from ALIGN."""
        if self._phase == "back" or v.elapsed >= self.p.step_timeout:
            return self._end_loop(v.t)
        return self._step_move(v)

    def step_force(self, v: Percept) -> tuple[float, float]:
        """F_i of Eq. 1 (base_link) as the step uses it: in contact, the part pointing into the payload is dropped
        (a robot cannot step into it)."""
        fx, fy = repulsion(list(v.robots) + ([v.beacon] if v.beacon else []), self.p.a, self.p.b)
        if v.surface is not None and self.contact:
            nx, ny = math.cos(v.surface), math.sin(v.surface)
            inward = fx * nx + fy * ny
            if inward > 0:
                fx, fy = fx - inward * nx, fy - inward * ny
        return fx, fy

    def step_length(self, force: float) -> float:
        """The length of a step under a force of magnitude ``force``: step_gain * |F|, at most step_length."""
        return min(self.p.step_length, self.p.step_gain * force)

    def _step_move(self, v: Percept) -> tuple[float, float]:
        """Phases "face" (turn in place towards F) and "go" (drive straight for the step's length); "back" next."""
        p = self.p
        if self._phase == "go":
            if v.t >= self._go_until - 1e-9 or self._blocked(v.robots, 0.0):
                self._phase = "back"
                return 0.0, 0.0
            return footbot.twist_to_wheels(p.step_speed, 0.0)
        fx, fy = self.step_force(v)
        force = math.hypot(fx, fy)
        if force < p.force_deadband:           # nothing pushes: no step
            self._phase = "back"
            return 0.0, 0.0
        heading = math.atan2(fy, fx)
        if abs(heading) > p.face_tolerance:
            w = max(-p.step_turn_rate, min(p.step_turn_rate, p.turn_gain * heading))
            return footbot.twist_to_wheels(0.0, w)
        self._phase = "go"
        self._go_until = v.t + self.step_length(force) / p.step_speed
        return footbot.twist_to_wheels(p.step_speed, 0.0)

    def _all_ready(self, t: float) -> bool:
        """Every live peer has reached READY in this cycle (or is past it) and the swarm is complete; or we have
        waited ``ready_timeout`` (a robot that cannot reach the payload must not block the others forever)."""
        if t - self.ready_since >= self.p.ready_timeout:
            return True
        peers = self.live_peers(t)
        for name, peer in peers.items():
            d = peer.data
            if name in self.distrusted:
                continue
            if d is None:
                return False
            if not (d.cycle > self.cycle or (d.cycle == self.cycle and d.ready)):
                return False
        gone = len(self.peers) - len(peers)          # heard once, silent since: no longer waited for
        return self.p.swarm_size <= 0 or len(peers) + 1 >= self.p.swarm_size - gone

    # ---- behaviours -------------------------------------------------------------------------------------------
    def _turn(self, error: float) -> tuple[float, float]:
        w = max(-self.p.turn_max_rate, min(self.p.turn_max_rate, self.p.turn_gain * error))
        return footbot.twist_to_wheels(0.0, w)

    def _drive(self, heading_error: float, speed: float) -> tuple[float, float]:
        w = max(-self.p.drive_max_rate, min(self.p.drive_max_rate, self.p.turn_gain * heading_error))
        v = speed * max(0.0, math.cos(heading_error))
        return footbot.twist_to_wheels(v, w)

    @staticmethod
    def _avoid(gx: float, gy: float, robots, rng: float, weight: float, push: float, ahead: float | None = None):
        """The direction (gx, gy) plus, for every robot ahead closer than ``rng`` rim to rim, a push away from it
        and round it (weight falling off quadratically with the gap). "Ahead" is within 90 degrees of ``ahead``
        (base_link), or of the current direction, updated robot by robot, when ``ahead`` is None."""
        for r in robots:
            gap = r.range - 2 * footbot.RADIUS
            if gap >= rng:
                continue
            off = wrap(r.bearing - (math.atan2(gy, gx) if ahead is None else ahead))
            if abs(off) > math.pi / 2:
                continue
            w = weight * ((rng - gap) / rng) ** 2
            slip = r.bearing - math.pi / 2 if off > 0 else r.bearing + math.pi / 2
            gx += w * (push * math.cos(r.bearing + math.pi) + math.cos(slip))
            gy += w * (push * math.sin(r.bearing + math.pi) + math.sin(slip))
        return gx, gy

    def _approach(self, beacon, robots) -> tuple[float, float]:
        """Head for the beacon; a robot (or a ghost) closer than ``avoid_range`` (rim to rim) pushes this one away and
        round it."""
        if beacon is None:
            return self._turn(self.p.search_turn)
        if self.p.detour:
            wheels = self._detour(beacon, robots)
            if wheels is not None:
                return wheels
            return self._drive(beacon.bearing, self.p.approach_speed)   # no push back at a distance
        gx, gy = self._avoid(math.cos(beacon.bearing), math.sin(beacon.bearing), (*robots, *self._ghost_now),
                             self.p.avoid_range,
                             self.p.avoid_weight, self.p.avoid_push, ahead=beacon.bearing)
        return self._drive(math.atan2(gy, gx), self.p.approach_speed)

    def _detour(self, beacon, robots) -> tuple[float, float] | None:
        """``detour``: while a body touching this robot (``detour_gap``) lies across the straight way to the beacon,
        go through a gap between two bodies wide enough for it (:meth:`_gap_in`), else round the crowd with it on
        the inside (the side chosen when the way was first blocked, the side of the line to the beacon with fewer of
        the robots heard, is kept), steering to keep ``detour_keep`` from it. None once the way in is free."""
        p = self.p
        r2 = 2 * footbot.RADIUS
        near = [r for r in (*robots, *self._ghost_now) if r.range - r2 < p.detour_gap]
        blocking = [r for r in near if r.range * math.cos(r.bearing - beacon.bearing) > 0.0
                    and abs(r.range * math.sin(r.bearing - beacon.bearing)) < r2]
        if not blocking:
            self._detour_side = 0
            return None
        gap = self._gap_in(beacon, near)
        if gap is not None:                  # two bodies with room between them for this robot: in through it
            self._detour_side = 0
            return self._drive(gap, p.approach_speed)
        if self._detour_side == 0:       # round the side of the way in with fewer robots heard
            right = sum(math.sin(r.bearing - beacon.bearing) < 0.0 for r in robots)
            self._detour_side = 1 if 2 * right >= len(robots) else -1
        side = self._detour_side
        travel = beacon.bearing + side * math.pi / 2          # round the beacon, the crowd on the inside
        inside = [r.range - r2 for r in near if abs(wrap(r.bearing - beacon.bearing)) < math.pi / 2]
        bend = max(-p.slide_max_bend, min(p.slide_max_bend, p.slide_gap_gain * (min(inside) - p.detour_keep)))
        heading = travel - side * bend                         # hug the crowd: in if the gap grows, out if it shrinks
        for r in near:                                         # a body in the way round: go round it too
            if abs(wrap(r.bearing - travel)) < p.blocked_angle:
                out = r.bearing + side * math.pi / 2
                if side * wrap(out - heading) > 0.0:
                    heading = out
        heading = wrap(heading)
        if abs(heading) > p.slide_turn_first:
            return self._turn(heading)
        return self._drive(heading, p.approach_speed)

    @staticmethod
    def _gap_in(beacon, near) -> float | None:
        """The heading (base_link) through a gap between two of the ``near`` bodies (adjacent by bearing) that is
        wide enough for this robot (4R apart, centre to centre) and leads towards the beacon's side, the one closest
        to the beacon's bearing; aimed 2R beyond the gap's middle, so the robot passes through. None: no such gap."""
        r2 = 2 * footbot.RADIUS
        front = sorted(near, key=lambda r: wrap(r.bearing - beacon.bearing))
        best = None
        for a, b in zip(front, front[1:]):
            ax, ay = a.range * math.cos(a.bearing), a.range * math.sin(a.bearing)
            bx, by = b.range * math.cos(b.bearing), b.range * math.sin(b.bearing)
            width = math.hypot(bx - ax, by - ay)
            if width < 2 * r2:
                continue
            nx, ny = (ay - by) / width, (bx - ax) / width          # normal to the pair, pointing away from us
            if nx * (ax + bx) + ny * (ay + by) < 0.0:
                nx, ny = -nx, -ny
            heading = math.atan2((ay + by) / 2 + r2 * ny, (ax + bx) / 2 + r2 * nx)
            if abs(wrap(heading - beacon.bearing)) >= math.pi / 2:
                continue                                         # a gap behind, away from the payload
            if best is None or abs(wrap(heading - beacon.bearing)) < abs(wrap(best - beacon.bearing)):
                best = heading
        return best

    def _tangent(self, surface: float, side: int) -> float:
        """Heading (base_link) that moves along the payload: ccw (+1) keeps it on the left, cw (-1) on the right."""
        return wrap(surface - side * math.pi / 2)

    def _along(self, surface: float, x: float, y: float) -> float:
        """Component of the vector (x, y) (base_link) along the payload's counter-clockwise tangent."""
        t_ccw = self._tangent(surface, +1)
        return x * math.cos(t_ccw) + y * math.sin(t_ccw)

    def _slide(self, side: int, speed: float, rays, surface) -> tuple[float, float]:
        """Move along the payload in direction ``side`` at ``speed`` m/s, steering to keep ``slide_gap`` from it.

        The heading set-point is the tangent, bent towards the payload when the gap (from the highest proximity
        reading, inverting the sensor model) is too large and away when too small."""
        p_s = max(v for _, v in rays)
        gap = footbot.proximity_distance(p_s) if p_s < 1.0 else 0.0
        bend = max(-self.p.slide_max_bend, min(self.p.slide_max_bend, self.p.slide_gap_gain * (gap - self.p.slide_gap)))
        err = wrap(self._tangent(surface, side) + side * bend)
        if abs(err) > self.p.slide_turn_first:   # facing the wrong way: turn in place first
            return self._turn(err)
        return self._drive(err, speed)

    def _blocked(self, robots, heading: float) -> bool:
        """Another robot (or a ghost) right ahead along ``heading``."""
        return any(self._in_the_way(r, heading) for r in (*robots, *self._ghost_now))

    def _in_the_way(self, r: Reading, heading: float) -> bool:
        """The body read by ``r`` is right ahead along ``heading``: closer than ``blocked_gap`` rim to rim, within
        ``blocked_angle`` of it."""
        return r.range < 2 * footbot.RADIUS + self.p.blocked_gap and abs(wrap(r.bearing - heading)) < self.p.blocked_angle

    def _disperse(self, beacon, robots, rays, surface, t) -> tuple[float, float]:
        """Eq. 1 projected on the payload's tangent: slide the way the repulsion pushes, staying in contact."""
        if surface is None:
            return self._approach(beacon, robots)
        f_t = self._along(surface, *repulsion(list(robots) + ([beacon] if beacon else []), self.p.a, self.p.b))
        if abs(f_t) < self.p.force_deadband * (self.p.force_release if self._side else 1.0):   # hysteresis
            self._side = 0
            return 0.0, 0.0
        self._side = 1 if f_t > 0 else -1
        speed = self.p.disperse_max_speed * math.tanh(abs(f_t) / self.p.force_scale)
        return self._slide(self._side, speed, rays, surface)

    def _make_room(self, robots, rays, surface, t) -> tuple[float, float]:
        """READY holds contact; while some live peer is still not ready (often blocked behind a row of ready robots
        in a cluster start), ready robots slide slowly along the repulsion so the row opens up for it."""
        if surface is None or self.p.goal:
            return 0.0, 0.0
        waiting = any(p.data is not None and p.data.cycle == self.cycle and not p.data.ready
                      for p in self.live_peers(t).values())
        if not waiting:
            return 0.0, 0.0
        side, force = self._away_from(robots, surface)
        if not side or self._blocked(robots, self._tangent(surface, side)):
            return 0.0, 0.0
        return self._slide(side, self.p.make_room_speed * math.tanh(force / self.p.force_scale), rays, surface)

    def _away_from(self, peers, surface) -> tuple[int, float]:
        """Eq. 1 from ``peers`` alone (no beacon) along the payload's tangent: the way it pushes (+1 ccw, -1 cw, 0
        inside ``force_deadband``) and its size (READY's make-room, REFINE's room for outsiders)."""
        f_t = self._along(surface, *repulsion(peers, self.p.a, 0.0))
        if abs(f_t) < self.p.force_deadband:
            return 0, abs(f_t)
        return (1 if f_t > 0 else -1), abs(f_t)

    def _wall_follow(self, rays, beacon) -> tuple[float, float]:
        """Eq. 2 as the paper states it: the inside is the side with the larger summed proximity."""
        if not rays:
            return self._approach(beacon, [])
        left = sum(v for a, v in rays if 0 < wrap(a) < math.pi)
        right = sum(v for a, v in rays if wrap(a) < 0)
        inside_left = left >= right
        if self._side == 0:
            self._side = 1 if inside_left else -1
        p_s = max(v for _, v in rays)
        return wall_follow_wheels(inside_left, p_s, self.p.outer_speed_cm_s, self.p.inner_base_cm_s,
                                  self.p.turning_coefficient, self.p.offset)

    def _centroid_error(self, beacon, robots) -> tuple[float, float, float]:
        """Support-centroid error estimated on board: mean position of the robots touching the payload (self
        included, at the origin) minus the beacon position, in base_link. -> (ex, ey, |e|)."""
        xs, ys = [0.0] if self.contact else [], [0.0] if self.contact else []
        for r in robots:
            peer = self.peers.get(r.sender)
            if peer and peer.data and peer.data.contact and r.sender not in self.rogue and not (
                    r.sender in self.distrusted and self._moving.get(r.sender, True)):
                xs.append(r.range * math.cos(r.bearing))
                ys.append(r.range * math.sin(r.bearing))
        if self.relay is not None and self._pose is not None:   # the carriers it cannot hear, as peers relay them
            for bx, by in self.relay.unheard_carriers(self._pose, self._now,
                                                      self.rogue | self.distrusted | self.ghosts.keys()):
                xs.append(bx)
                ys.append(by)
        if not xs or beacon is None:
            return 0.0, 0.0, float("nan")
        ex = sum(xs) / len(xs) - beacon.range * math.cos(beacon.bearing)
        ey = sum(ys) / len(ys) - beacon.range * math.sin(beacon.bearing)
        return ex, ey, math.hypot(ex, ey)

    def _refine(self, beacon, robots, rays, surface, t) -> tuple[float, float]:
        """Beyond the paper: slide along the payload against the estimated centroid error (a distributed gradient
        step on |centroid - CoM|^2: moving robot i by d moves the centroid by d/n).

        A local minimum (every robot's side normal to the error, e.g. three robots on the cross's arms) is left by
        exploring: a robot with no gradient to follow, while the estimated error stays above ``explore_error`` and
        has not fallen for ``explore_after`` s, slides along the payload (ccw first) until going on that way reduces
        the error (it has rounded a corner), for at most ``explore_time`` s, and gives up if the error more than
        doubles; then it follows the gradient again. An exploration that found nothing makes the next one go the
        other way. A robot blocked by a neighbour while the swarm is stuck explores away from it (makes room)."""
        if surface is None or beacon is None:
            return self._approach(beacon, robots)
        p = self.p
        p_touch = p.contact_threshold
        if max(v for _, v in rays) < p_touch:   # not touching (pushed off, or wedged beside a dead body): it
            return self._close_in(robots, rays, surface)      # carries nothing where it is: back to the payload
        if p.refine_room > 0.0:
            wheels = self._room_for_outsiders(robots, rays, surface)
            if wheels is not None:
                return wheels
        ex, ey, e = self._centroid_error(beacon, robots)
        g = self._along(surface, ex, ey)                   # error along the ccw tangent
        if self._explore_since is not None:
            d = self._explore_dir
            downhill = -g * d > p.explore_downhill * p.refine_deadband     # going on this way now reduces the error
            elapsed = t - self._explore_since
            worse = e > p.explore_give_up * self._explore_from + p.explore_give_up_margin   # too costly: give up
            if elapsed < p.explore_time and not (downhill and elapsed >= p.explore_min_time) and not worse:
                if self._blocked(robots, self._tangent(surface, d)):
                    return 0.0, 0.0
                self._side = d
                return self._slide(d, p.refine_max_speed, rays, surface)
            self._explore_since = None
            if not downhill:
                self._explore_dir = -d                      # nothing found this way: next time, the other way
            self._progress = (e, t)
        if self._progress is None or abs(e - self._progress[0]) > p.explore_progress:
            self._progress = (e, t)          # the swarm is still making progress (or was set back: a newcomer)
        want = 0 if abs(g) < p.refine_deadband else (-1 if g > 0 else 1)
        if p.refine_push:
            pushed, for_room = self._pushed_by(robots, surface)
            if pushed and (for_room or want != -pushed):   # a blocked neighbour behind wants to come this way
                self._side = pushed
                if self._blocked(robots, self._tangent(surface, pushed)):
                    self._push, self._for_room = pushed, for_room
                    return 0.0, 0.0
                return self._slide(pushed, p.refine_max_speed, rays, surface)
        if want == 0:
            self._side = 0
            if self._stuck(e, t):
                self._explore_since, self._explore_from = t, e
            return 0.0, 0.0
        side = want
        if self._blocked(robots, self._tangent(surface, side)):
            if p.refine_push:
                self._side, self._push = 0, side
                return 0.0, 0.0
            # a neighbour is in the way (often one that wants to come this way): if the swarm is stuck, make room
            self._side = 0
            if self._stuck(e, t):
                self._explore_since, self._explore_dir, self._explore_from = t, -side, e
            return 0.0, 0.0
        self._side = side
        speed = min(p.refine_max_speed, p.refine_gain * abs(g))
        return self._slide(side, max(speed, p.refine_min_speed), rays, surface)

    def _pushed_by(self, robots, surface) -> tuple[int, bool]:
        """``refine_push``: the way (+1 ccw, -1 cw) a touching neighbour behind this robot is blocked from sliding
        (its broadcast), 0 if none; and whether that push makes room for a robot out of reach (it goes before this
        robot's own gradient)."""
        for r in robots:
            d = self.peers[r.sender].data
            if d is not None and d.push and r.sender not in self.distrusted and \
                    self._in_the_way(r, self._tangent(surface, -d.push)):
                return d.push, d.for_room
        return 0, False

    def _room_for_outsiders(self, robots, rays, surface) -> tuple[float, float] | None:
        """REFINE, ``refine_room``: a live peer out of contact (or out of reach and asking for room) close by (its
        rim within ``refine_room`` of this one's) is looking for a place on an outline that the carriers fill: slide
        away from it along the payload (Eq. 1 from those peers alone, at ``make_room_speed``), so that a gap opens
        where it is. None: nobody is looking."""
        outsiders = [r for r in robots if r.range - 2 * footbot.RADIUS < self.p.refine_room
                     and r.sender not in self.distrusted and (d := self.peers[r.sender].data) is not None
                     and (d.room or not d.contact)]
        if not outsiders:
            return None
        side, _ = self._away_from(outsiders, surface)
        if not side:
            return 0.0, 0.0
        self._side = side
        self._progress = None
        if self._blocked(robots, self._tangent(surface, side)):
            if self.p.refine_push:                  # the neighbour ahead makes way in turn, before its gradient
                self._push, self._for_room = side, True
            return 0.0, 0.0
        return self._slide(side, self.p.make_room_speed, rays, surface)

    def _close_in(self, robots, rays, surface) -> tuple[float, float]:
        """REFINE without contact, the payload in sight: drive in to it; if a body (a peer, or a dead one's ghost)
        is in the way, slide along the payload (the last way that was free, else ccw) until the way in is free."""
        speed = self.p.close_in_speed
        if not self._blocked(robots, surface):
            return self._drive(surface, speed)
        self._room = True                      # a body in the way in: the neighbours make room (refine_room)
        side = self._close_in_side or 1
        if self._blocked(robots, self._tangent(surface, side)):
            side = -side
            if self._blocked(robots, self._tangent(surface, side)):
                return 0.0, 0.0                # boxed in: wait for the neighbours to move
        self._close_in_side = side
        return self._slide(side, speed, rays, surface)

    def _stuck(self, e: float, t: float) -> bool:
        """REFINE: the estimated error is above the goal and has not fallen for ``explore_after`` seconds."""
        return e > self.p.explore_error and t - self._progress[1] >= self.p.explore_after

    # ---- planned methods: go to a world-frame slot (positioning sensor) ----------------------------------------
    def _goto(self, s: Sensors, beacon, robots) -> tuple[float, float]:
        """Reach the world-frame slot: out to a lane circle round the CoM beacon (clear of the payload and of the
        robots already holding their slots), along it the short way, then straight in to the slot."""
        if s.pose is None:
            return 0.0, 0.0
        p = self.p
        x, y, yaw = s.pose
        gx, gy = p.goal
        dist = math.hypot(gx - x, gy - y)
        if dist < p.goal_tolerance:
            self._enter(State.HOLD, s.t)
            return 0.0, 0.0
        tx, ty = gx, gy
        if beacon is not None:
            bx = x + beacon.range * math.cos(yaw + beacon.bearing)
            by = y + beacon.range * math.sin(yaw + beacon.bearing)
            lane = p.lane_radius or math.hypot(gx - bx, gy - by) + p.lane_margin
            th_me = math.atan2(y - by, x - bx)
            dth = wrap(math.atan2(gy - by, gx - bx) - th_me)
            if abs(dth) > p.lane_join_angle:
                # a carrot on the lane, a little ahead round the circle (spiralling out if still inside it)
                step = math.copysign(min(abs(dth), p.lane_carrot), dth)
                r = lane if math.hypot(x - bx, y - by) > lane - p.lane_band else \
                    min(lane, math.hypot(x - bx, y - by) + p.lane_spiral)
                tx, ty = bx + r * math.cos(th_me + step), by + r * math.sin(th_me + step)
        heading = math.atan2(ty - y, tx - x)
        hx, hy = math.cos(heading - yaw), math.sin(heading - yaw)
        if dist > p.goto_avoid_until:           # keep clear of the others on the way
            hx, hy = self._avoid(hx, hy, robots, p.goto_avoid_range, p.goto_avoid_weight, p.avoid_push)
        err = math.atan2(hy, hx)
        final = (tx, ty) == (gx, gy)
        speed = min(p.approach_speed, p.goal_speed_gain * dist + p.goal_min_speed) if final else p.approach_speed
        if abs(err) > p.goal_turn_first:
            return self._turn(err)
        return self._drive(err, speed)

    def _hold(self, s: Sensors) -> tuple[float, float]:
        if s.pose is None:
            return 0.0, 0.0
        p = self.p
        x, y, yaw = s.pose
        dx, dy = p.goal[0] - x, p.goal[1] - y
        dist = math.hypot(dx, dy)
        if dist < p.hold_band * p.goal_tolerance:
            return 0.0, 0.0
        to_goal = wrap(math.atan2(dy, dx) - yaw)
        if abs(to_goal) > p.goal_turn_first and dist > p.hold_turn_min:
            return self._turn(to_goal)
        # small errors: creep forwards or backwards without turning round
        v = max(-p.hold_max_speed, min(p.hold_max_speed, p.hold_gain * dist * math.cos(to_goal)))
        return footbot.twist_to_wheels(v, p.turn_gain * wrap(to_goal if v >= 0 else to_goal + math.pi)
                                       * p.hold_turn_scale)

    def _hold_done(self, t: float) -> bool:
        """Every trusted live peer holds its slot (or is past it), or this robot has held for ``hold_timeout``."""
        if t - self.since >= self.p.hold_timeout:
            return True
        peers = self.trusted_peers(t)
        return all(p.data is not None and p.data.state in (State.HOLD, State.READY, State.REFINE)
                   for p in peers.values())
