"""REFINE (beyond the paper): slide along the payload against the estimated support-centroid error, explore out of
local minima, and make room in a crowd (docs/controller.md). Pure."""
from __future__ import annotations

from dataclasses import dataclass

from swarm_core import footbot

from ..states import State
from .behaviour import Behaviour
from .dispersion import away_from
from .motion import along, tangent
from .perception import P, Percept


@dataclass
class RefineParams:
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
    push_hold: float = P(0.05, "REFINE, ``refine_push``: a robot holds against a neighbour's push only while its own "
                               "gradient along the payload (the other way) is at least this share of the estimated "
                               "error; below it the error is all but normal to its side and the gradient's sign is "
                               "the surface bearing's noise (a face normal to the error held two packed rows back)")
    close_in_speed: float = P(0.03, "[m/s] REFINE out of contact (pushed off, or wedged beside a dead body): speed "
                                    "back to the payload, or along it to a free place when a body is in the way")


class Refine(Behaviour):
    NAME = "refine"
    HANDLERS = {State.REFINE: "on_refine"}

    def __init__(self, controller):
        super().__init__(controller)
        self._progress = None       # (lowest estimated error, sim time it was reached)
        self._explore_since = None  # sim time the current exploration began
        self.explore_dir = 1        # direction of the next exploration (+1 ccw, -1 cw)
        self._explore_from = 0.0    # estimated error when the current exploration began
        self._close_in_side = 0     # out of contact: the way along the payload last taken

    def entered(self, state, t: float) -> None:
        if state == State.GOTO_SLOT:           # a new plan: a new start
            self._explore_since, self._progress = None, None

    def on_refine(self, v: Percept):
        """Slide along the payload against the estimated centroid error (a distributed gradient step on
        |centroid - CoM|^2: moving robot i by d moves the centroid by d/n).

        A local minimum (every robot's side normal to the error, e.g. three robots on the cross's arms) is left by
        exploring: a robot with no gradient to follow, while the estimated error stays above ``explore_error`` and
        has not fallen for ``explore_after`` s, slides along the payload (ccw first) until going on that way reduces
        the error (it has rounded a corner), for at most ``explore_time`` s, and gives up if the error more than
        doubles; then it follows the gradient again. An exploration that found nothing makes the next one go the
        other way. A robot blocked by a neighbour while the swarm is stuck explores away from it (makes room)."""
        c, p, m = self.c, self.c.p, self.c.motion
        beacon, robots, rays, surface, t = v.beacon, v.robots, v.rays, v.surface, v.t
        if surface is None or beacon is None:
            return c.approach.approach(beacon, robots)
        if max(x for _, x in rays) < p.contact_threshold:   # not touching (pushed off, or wedged beside a dead
            return self._close_in(robots, rays, surface)    # body): it carries nothing where it is: back to it
        if p.refine_room > 0.0:
            wheels = self._room_for_outsiders(robots, rays, surface)
            if wheels is not None:
                return wheels
        ex, ey, e = c.estimate                             # (this tick's, from the same readings)
        g = along(surface, ex, ey)                   # error along the ccw tangent
        if self._explore_since is not None:
            d = self.explore_dir
            downhill = -g * d > p.explore_downhill * p.refine_deadband     # going on this way now reduces the error
            elapsed = t - self._explore_since
            worse = e > p.explore_give_up * self._explore_from + p.explore_give_up_margin   # too costly: give up
            if elapsed < p.explore_time and not (downhill and elapsed >= p.explore_min_time) and not worse:
                if m.blocked(robots, tangent(surface, d)):
                    return 0.0, 0.0
                c.side = d
                return m.slide(d, p.refine_max_speed, rays, surface)
            self._explore_since = None
            if not downhill:
                self.explore_dir = -d                      # nothing found this way: next time, the other way
            self._progress = (e, t)
        if self._progress is None or abs(e - self._progress[0]) > p.explore_progress:
            self._progress = (e, t)          # the swarm is still making progress (or was set back: a newcomer)
        want = 0 if abs(g) < p.refine_deadband else (-1 if g > 0 else 1)
        if p.refine_push:
            pushed, for_room = self._pushed_by(robots, surface)
            firm = want if abs(g) >= p.push_hold * e else 0     # a gradient that can hold against the push
            if pushed and (for_room or firm != -pushed):   # a blocked neighbour behind wants to come this way
                c.side = pushed
                if m.blocked(robots, tangent(surface, pushed)):
                    c.push, c.for_room = pushed, for_room
                    return 0.0, 0.0
                return m.slide(pushed, p.refine_max_speed, rays, surface)
        if want == 0:
            c.side = 0
            if self._stuck(e, t):
                self._explore_since, self._explore_from = t, e
            return 0.0, 0.0
        side = want
        if m.blocked(robots, tangent(surface, side)):
            if p.refine_push:
                c.side, c.push = 0, side
                return 0.0, 0.0
            # a neighbour is in the way (often one that wants to come this way): if the swarm is stuck, make room
            c.side = 0
            if self._stuck(e, t):
                self._explore_since, self.explore_dir, self._explore_from = t, -side, e
            return 0.0, 0.0
        c.side = side
        speed = min(p.refine_max_speed, p.refine_gain * abs(g))
        return m.slide(side, max(speed, p.refine_min_speed), rays, surface)

    def _pushed_by(self, robots, surface) -> tuple[int, bool]:
        """``refine_push``: the way (+1 ccw, -1 cw) a touching neighbour behind this robot is blocked from sliding
        (its broadcast), 0 if none; and whether that push makes room for a robot out of reach (it goes before this
        robot's own gradient)."""
        c = self.c
        for r in robots:
            d = c.peers.data(r.sender)
            if d is not None and d.push and r.sender not in c.peers.distrusted and \
                    c.motion.in_the_way(r, tangent(surface, -d.push)):
                return d.push, d.for_room
        return 0, False

    def _room_for_outsiders(self, robots, rays, surface) -> tuple[float, float] | None:
        """``refine_room``: a live peer out of contact (or out of reach and asking for room) close by (its rim
        within ``refine_room`` of this one's) is looking for a place on an outline that the carriers fill: slide
        away from it along the payload (Eq. 1 from those peers alone, at ``make_room_speed``), so that a gap opens
        where it is. None: nobody is looking."""
        c, p = self.c, self.c.p
        outsiders = [r for r in robots if r.range - 2 * footbot.RADIUS < p.refine_room
                     and r.sender not in c.peers.distrusted and (d := c.peers.data(r.sender)) is not None
                     and (d.room or not d.contact)]
        if not outsiders:
            return None
        side, _ = away_from(p, outsiders, surface)
        if not side:
            return 0.0, 0.0
        c.side = side
        self._progress = None
        if c.motion.blocked(robots, tangent(surface, side)):
            if p.refine_push:                  # the neighbour ahead makes way in turn, before its gradient
                c.push, c.for_room = side, True
            return 0.0, 0.0
        return c.motion.slide(side, p.make_room_speed, rays, surface)

    def _close_in(self, robots, rays, surface) -> tuple[float, float]:
        """Without contact, the payload in sight: drive in to it; if a body (a peer, or a dead one's ghost) is in
        the way, slide along the payload (the last way that was free, else ccw) until the way in is free."""
        c, m = self.c, self.c.motion
        speed = c.p.close_in_speed
        if not m.blocked(robots, surface):
            return m.drive(surface, speed)
        c.room = True                      # a body in the way in: the neighbours make room (refine_room)
        side = self._close_in_side or 1
        if m.blocked(robots, tangent(surface, side)):
            side = -side
            if m.blocked(robots, tangent(surface, side)):
                return 0.0, 0.0                # boxed in: wait for the neighbours to move
        self._close_in_side = side
        return m.slide(side, speed, rays, surface)

    def _stuck(self, e: float, t: float) -> bool:
        """The estimated error is above the goal and has not fallen for ``explore_after`` seconds."""
        return e > self.c.p.explore_error and t - self._progress[1] >= self.c.p.explore_after
