"""The controller of one foot-bot: the state machine that runs its behaviour families (pure: no rclpy).

``Controller.step(sensors) -> (left, right)`` wheel speeds in m/s. The controller sees only its own sensors: the
24-ray proximity ring and the range-and-bearing readings (other robots and the payload's CoM beacon, with the bytes
they broadcast), and the positioning sensor where a method needs it. It never sees the ground truth.

States (the paper's Fig. 1, and this project's; :class:`~swarm_agent.states.State`):

ALIGN -> APPROACH -> READY -> DISPERSE -> WALL_FOLLOW -> STEP -> (APPROACH ... N loops) -> DONE
                                                                         \\-> REFINE (option ``refine``)
GOTO_SLOT -> HOLD [-> READY -> REFINE]            planned methods (``goal`` set; needs the positioning sensor)
(any end) -> TRANSPORT <-> ARRIVED                  a goal beacon heard (:mod:`.transport`)

Each state is handled by one behaviour family (one module each: :mod:`.approach`, :mod:`.ready`,
:mod:`.dispersion`, :mod:`.wall_follow`, :mod:`.refine`, :mod:`.planned`, :mod:`.transport`); a method
(:mod:`swarm_agent.methods`) lists the families its controller is made of. What every family shares is here: the
state and its clock, this tick's :class:`~.perception.Percept`, the peer model (:mod:`.peers`), the motion primitives
(:mod:`.motion`), the broadcast, and a malicious agent's attack (:mod:`swarm_core.attacks`).
"""
from __future__ import annotations

import math

from swarm_core import attacks, footbot

from .. import protocol
from ..states import State
from .approach import Approach
from .dispersion import DISPERSIONS, SlideDispersion
from .motion import Motion, tangent
from .params import Params
from .peers import PeerModel
from .perception import Percept, Sensors, payload_rays, surface_direction
from .planned import Slots
from .ready import Ready
from .refine import Refine
from .transport import Transport
from .wall_follow import WallFollow

# the families of every built-in method; the one named "dispersion" is replaced by the reading ``dispersion`` names
FAMILIES = (Approach, Ready, SlideDispersion, WallFollow, Refine, Slots, Transport)
_ATTACK_STATES = (State.ALIGN, State.APPROACH, State.FAILED)    # states in which no attack drives


class Controller:
    def __init__(self, name: str, params: Params | None = None, families=FAMILIES):
        params = params or Params()
        self.name = name
        self.peers = PeerModel(name, params)
        self.p = params
        self.motion = Motion(self)
        self.state = State.GOTO_SLOT if self.p.goal else State.ALIGN
        self.since = None          # sim time the current state began
        self.cycle = 0
        self.ready = False
        self.ready_since = 0.0
        self.contact = False
        self.estimate = (0.0, 0.0, float("nan"))   # this tick's support-centroid error (ex, ey, |e|), base_link
        self.side = 0              # current travel direction along the payload: +1 ccw, -1 cw, 0 none
        self.push = 0              # this tick's broadcast: the way it is blocked from sliding (``refine_push``) ...
        self.room = False          # ... out of reach with a body in the way in (``refine_room``) ...
        self.for_room = False      # ... and whether its push makes room for such a robot
        self.grip = False          # this tick's gripper command (TRANSPORT, ARRIVED)
        self.pose = None           # this tick's pose (positioning sensor), if any
        self.now = 0.0             # this tick's sim time
        self.period = 0.1          # the control period, from the input stamps (relay ages)
        self.plan_roster: frozenset | None = None   # ``replan``: the robots the current plan is for
        self.replan_request: tuple | None = None    # ``replan``: the robots heard, once they differ from the plan's
        self.replan_at = math.inf                    # ``replan``: sim time the requested plan takes effect
        self.roster: frozenset | None = None   # DONE: the live peers when it began (adaptation)
        self.transitions: list[tuple[float, str]] = []
        self.attack = attacks.get(self.p.attack) if self.p.attack else None
        self.families = []
        self._handlers = {State.FAILED: self._on_stopped}
        for cls in families:
            if cls.NAME == SlideDispersion.NAME:
                cls = DISPERSIONS[self.p.dispersion].family
            family = cls(self)
            if cls.NAME in vars(self):
                raise ValueError(f"behaviour family name {cls.NAME!r} is taken (a controller attribute or family)")
            setattr(self, cls.NAME, family)
            self.families.append(family)
            self._handlers.update({State(s): getattr(family, h) for s, h in cls.HANDLERS.items()})
        # the families that look at every tick before the state's handler (``before(percept)``: e.g. a start)
        self._before = [f.before for f in self.families if hasattr(f, "before")]

    @property
    def p(self) -> Params:
        return self._p

    @p.setter
    def p(self, value: Params) -> None:     # (a re-plan's new goal): the peer model reads the same parameters
        self._p = self.peers.p = value

    def handler(self, state: State):
        """The method that handles ``state`` (the table the families made)."""
        return self._handlers[state]

    def enter(self, state: State, t: float) -> None:
        if state != self.state or self.since is None:
            self.transitions.append((t, State(state).name))
        self.state = State(state)
        self.since = t
        if state == State.READY:
            self.ready = True
            self.ready_since = t
        if state == State.DONE:
            self.roster = frozenset(self.peers.live(t))
        for family in self.families:
            family.entered(state, t)

    @property
    def com_error_estimate(self) -> float:
        """|this tick's estimated support-centroid error| (NaN if unknown), as the agent reports it."""
        return self.estimate[2]

    def fail(self) -> None:
        """Stop for good (the node calls this when the controller raised)."""
        self.state = State.FAILED

    def set_plan(self, roster, goal, t: float) -> None:
        """The answer to :attr:`replan_request` (:meth:`~.planned.Slots.set_plan`)."""
        self.slots.set_plan(roster, goal, t)

    def centroid_error(self, beacon, robots) -> tuple[float, float, float]:
        """This robot's estimate of the support-centroid error, in base_link (:meth:`.PeerModel.centroid_error`)."""
        return self.peers.centroid_error(beacon, robots, self.contact, self.pose, self.now)

    def broadcast(self) -> bytes:
        """What this robot puts in its range-and-bearing data this tick."""
        if self.attack is not None and self.attack.lies:   # ready, touching and finished, always
            return protocol.encode(State.DONE, self.cycle, True, True)
        head = protocol.encode(self.state, self.cycle, self.ready, self.contact, self.push, self.room,
                               self.for_room)
        relay = self.peers.relay
        if relay is None or self.pose is None:
            return head
        return head + protocol.encode_relay(self.pose[:2], relay.entries(self.now, self.period))

    def step(self, s: Sensors) -> tuple[float, float]:
        """One control step: the wheel speeds (left, right) [m/s] for this tick."""
        p = self.p
        self.period = s.t - self.now if s.t > self.now else self.period
        self.now = s.t
        if self.since is None:
            self.enter(self.state, s.t)
        self.pose = s.pose
        beacon, robots = self.peers.observe(s)
        if p.replan:
            self.slots.check_roster(s.t)
        rays = payload_rays(p, s.proximity, list(s.rab) + list(self.peers.ghost_now))
        p_max = max((v for _, v in rays), default=0.0)
        self.contact = p_max >= (p.contact_release if self.contact else p.contact_threshold)
        surface = surface_direction(rays)
        self.estimate = self.centroid_error(beacon, robots) if beacon else (0.0, 0.0, float("nan"))
        view = Percept(s, beacon, robots, rays, p_max, surface, s.t - self.since, self.peers.ghost_now)
        self.push, self.room, self.for_room, self.grip = 0, False, False, False
        for before in self._before:
            before(view)
        wheels = self._handlers[self.state](view)
        a = self.attack
        if a is not None and a.drive and self.contact and surface is not None and self.state not in _ATTACK_STATES:
            heading = surface if a.drive == "into" else tangent(surface, 1)
            return self.motion.drive(heading, footbot.MAX_WHEEL_SPEED)
        return wheels

    def _on_stopped(self, v: Percept):
        return 0.0, 0.0
