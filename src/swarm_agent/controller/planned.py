"""GOTO_SLOT and HOLD, the planned methods: reach a world-frame slot with the positioning sensor and hold it; ask
for a new plan when the robots heard change (``replan``). Pure."""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

from shapely.geometry import Point, Polygon

from swarm_core import footbot

from ..states import State
from .behaviour import Behaviour
from .motion import avoid
from .perception import P, Percept, Sensors, wrap

# [m] the travel lane's clearance beyond the payload (the circle's beyond its farthest vertex, the outline lane's
# beyond the outline): a robot holding its slot and a robot passing by it do not touch
LANE_CLEARANCE = 3 * footbot.RADIUS + 0.05
TRAFFIC_GAP = 0.05                 # [m] rim to rim: a robot this close holds this one up (goto_give_up_range)


@dataclass
class SlotParams:
    goal: tuple = P((), "(x, y) world-frame slot for GOTO_SLOT; empty = potential methods")
    goal_tolerance: float = P(0.004, "[m] a slot is reached within this distance")
    goal_speed_gain: float = P(0.6, "[1/s] final approach to the slot: speed = gain * distance + goal_min_speed")
    goal_min_speed: float = P(0.004, "[m/s] see goal_speed_gain")
    goal_turn_first: float = P(0.6, "[rad] on the way to a slot, a larger heading error turns in place first")
    lane_radius: float = P(0.0, "[m] radius round the CoM of the travel lane (0 = slot distance + lane_margin)")
    lane_margin: float = P(0.25, "[m] default lane radius beyond the slot's distance from the CoM")
    lane: str = P("outline", "the planned methods' travel lane to a slot: 'outline' (along the payload's outline, "
                             "lane_outline) or 'circle' (round the CoM, lane_radius; measured both ways in "
                             "docs/controller.md)")
    lane_outline: tuple = P((), "[m] the payload's outline in the world frame (x0, y0, x1, y1, ...; the launcher "
                                "sets it) for lane 'outline'; empty = the circle (lane_radius)")
    lane_offset: float = P(round(LANE_CLEARANCE, 4),
                           "[m] outline lane: its distance from the payload (clear of the robots holding slots)")
    lane_join: float = P(0.12, "[m] outline lane: closer than this along it to the slot, leave it for the slot")
    lane_ahead: float = P(0.35, "[m] outline lane: how far ahead along it the steering target is")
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
    goto_give_up: float = P(15.0, "[s] hybrid: a slot not come 1 cm closer for this long is given up (a body on it, "
                                  "e.g. a robot that died there): READY, then the refinement, which finds a free "
                                  "place along the payload; 0 = never. Closer along the way it travels: on the "
                                  "outline lane, round the payload")
    goto_give_up_range: float = P(0.5, "[m] hybrid: farther than this from the slot (along the way it travels), the "
                                       "give-up's clock stands still while a robot beside this one is on its way to "
                                       "its own slot (traffic, which moves on; a body on the slot stops a robot "
                                       "within a robot's length or two of it); 0 = the clock always runs")
    hold_timeout: float = P(30.0, "[s] hybrid: longest wait in HOLD for the others to hold their slots (a robot "
                                  "that never gets there must not block the rest)")
    replan: bool = P(False, "planned methods: when the robots change (a peer of the plan lost: silent for "
                            "peer_timeout, or with relay declared lost by a robot that should hear it, "
                            "witness_range; or a robot not in the plan heard), ask for a plan for the robots left "
                            "and go to the new slot (the agent node asks /plan_grasp; every survivor computes the "
                            "same assignment)")
    replan_delay: float = P(10.0, "[s] a re-plan's slots take effect this long after the robots heard changed: the "
                                 "same tick for every survivor however long the planner takes (that tick waits up "
                                 "to 3 s wall for a late answer), so a run stays deterministic")


class Slots(Behaviour):
    NAME = "slots"
    HANDLERS = {State.GOTO_SLOT: "on_goto_slot", State.HOLD: "on_hold"}

    def __init__(self, controller):
        super().__init__(controller)
        self._closest, self._closest_t = math.inf, 0.0      # GOTO_SLOT's progress: nearest to the slot, and when
        self._ring = None                                   # ``lane_outline``: (its vertices, the lane) once built
        self._lane_at = None                                # the last place asked along it: (arguments, answer)

    def entered(self, state, t: float) -> None:
        if state == State.GOTO_SLOT:
            self._closest, self._closest_t = math.inf, t

    def on_goto_slot(self, v: Percept):
        if self._given_up(v.sensors, v.t, v.robots):
            self.c.enter(State.READY, v.t)
            return 0.0, 0.0
        return self._goto(v.sensors, v.beacon, v.robots)

    def _given_up(self, s: Sensors, t: float, robots) -> bool:
        """``goto_give_up`` (methods that refine after their slots): no centimetre of progress for that long; the
        clock stands still while the robot is in traffic far from its slot (``goto_give_up_range``)."""
        c = self.c
        if not (c.p.hold_then_refine and c.p.goto_give_up > 0) or s.pose is None or not c.p.goal:
            return False
        dist = self._way_left(s.pose[0], s.pose[1], *c.p.goal)
        if dist < self._closest - 0.01:
            self._closest, self._closest_t = dist, t
        elif 0 < c.p.goto_give_up_range < dist and self._in_traffic(robots):
            self._closest_t = t
        return t - self._closest_t >= c.p.goto_give_up

    def _in_traffic(self, robots) -> bool:
        """Held up by traffic that moves on: a robot beside this one (rims within ``TRAFFIC_GAP``) heard this tick
        that is itself on its way to its slot (its broadcast says GOTO_SLOT). Robots that hold, wait or refine do
        not move out of the way before the refinement, and a dead body (silent) never does."""
        peers = self.c.peers                  # (every robot read this tick is in its last_heard)
        return any(r.range < 2 * footbot.RADIUS + TRAFFIC_GAP and (d := peers.data(r.sender)) is not None
                   and d.state == State.GOTO_SLOT for r in robots)

    def on_hold(self, v: Percept):
        if self.c.p.hold_then_refine and self._hold_done(v.t):
            self.c.enter(State.READY, v.t)
        return self._hold(v.sensors)

    # ---- replan: the controller's planner interface (plan_roster, replan_request, replan_at, set_plan) ----------
    def check_roster(self, t: float) -> None:
        """``replan``: ask for a new plan (``replan_request``, the sorted names of the robots it counts, this one
        included) once a robot of the current plan is lost, or a robot not in the plan is heard; the answer is given
        with :meth:`set_plan` before the step of the first tick at or after ``replan_at``. Without ``relay`` a robot
        of the plan, heard before, is lost once silent for ``peer_timeout``, and the request is for the robots heard.
        With it, a robot is lost once declared so (by this robot or, relayed, by another that should have heard it:
        :meth:`.Relay.witness`), and the request is for the plan's robots less the lost ones and with the robots
        heard: the same roster for every robot that knows the same losses, whichever robots it hears (a swarm split
        round a big payload re-planned each half for itself before). A robot of the plan never heard yet (one that
        is to join) changes nothing."""
        c = self.c
        if c.plan_roster is None or c.replan_request is not None or not c.p.goal or c.state == State.FAILED:
            return
        live = set(c.peers.live(t)) | {c.name}
        relay = c.peers.relay
        if relay is not None:
            lost = {n for n in c.plan_roster if n in relay.lost and n != c.name}
            roster = (c.plan_roster | live) - lost
        else:
            lost = {n for n in c.plan_roster if n != c.name and n in c.peers.last_heard and n not in live}
            roster = live
        if lost or not live <= c.plan_roster:
            c.replan_request = tuple(sorted(roster))
            c.replan_at = t + c.p.replan_delay

    def set_plan(self, roster, goal, t: float) -> None:
        """The answer to ``replan_request``: the plan is now for ``roster``; ``goal`` is this robot's new slot
        (None: planning failed, keep the old one). A new slot starts a new cycle at GOTO_SLOT."""
        c = self.c
        c.replan_request, c.replan_at = None, math.inf
        c.plan_roster = frozenset(roster)
        if goal is None:
            return
        c.p = replace(c.p, goal=(float(goal[0]), float(goal[1])))
        c.cycle += 1
        c.ready = False
        c.enter(State.GOTO_SLOT, t)

    # ---- the motion ---------------------------------------------------------------------------------------------
    def _goto(self, s: Sensors, beacon, robots) -> tuple[float, float]:
        """Reach the world-frame slot: out to a lane circle round the CoM beacon (clear of the payload and of the
        robots already holding their slots), along it the short way, then straight in to the slot."""
        c, p = self.c, self.c.p
        if s.pose is None:
            return 0.0, 0.0
        x, y, yaw = s.pose
        gx, gy = p.goal
        dist = math.hypot(gx - x, gy - y)
        if dist < p.goal_tolerance:
            c.enter(State.HOLD, s.t)
            return 0.0, 0.0
        tx, ty = gx, gy
        if p.lane == "outline" and p.lane_outline:
            tx, ty = self._outline_target(x, y, gx, gy)
        elif beacon is not None:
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
            hx, hy = avoid(hx, hy, robots, p.goto_avoid_range, p.goto_avoid_weight, p.avoid_push)
        err = math.atan2(hy, hx)
        final = (tx, ty) == (gx, gy)
        speed = min(p.approach_speed, p.goal_speed_gain * dist + p.goal_min_speed) if final else p.approach_speed
        if abs(err) > p.goal_turn_first:
            return c.motion.turn(err)
        return c.motion.drive(err, speed)

    def _outline_target(self, x: float, y: float, gx: float, gy: float) -> tuple[float, float]:
        """``lane`` 'outline': the steering target on the lane that follows the payload's outline at
        ``lane_offset``: ``lane_ahead`` along it from this robot's nearest point, the short way round to the slot's;
        the slot itself once the two are within ``lane_join`` along the lane."""
        ring, s_me, ds = self._along_lane(x, y, gx, gy)
        if abs(ds) <= self.c.p.lane_join:
            return gx, gy
        q = ring.interpolate((s_me + math.copysign(min(abs(ds), self.c.p.lane_ahead), ds)) % ring.length)
        return q.x, q.y

    def _along_lane(self, x: float, y: float, gx: float, gy: float):
        """The outline lane (a shapely ring), this robot's place along it and the signed way along it to the
        slot's place, the short way round."""
        p = self.c.p
        key = (p.lane_outline, p.lane_offset)
        if self._ring is None or self._ring[0] != key:      # (once per outline: not on the hot path)
            v = p.lane_outline
            self._ring = (key, Polygon(list(zip(v[0::2], v[1::2]))).buffer(p.lane_offset, quad_segs=4).exterior)
            self._lane_at = None
        ring = self._ring[1]
        # a GOTO_SLOT tick asks twice for the same place (the give-up's progress, then the steering): project once
        if self._lane_at is None or self._lane_at[0] != (x, y, gx, gy):
            length = ring.length
            s_me, s_goal = ring.project(Point(x, y)), ring.project(Point(gx, gy))
            self._lane_at = ((x, y, gx, gy), (ring, s_me, (s_goal - s_me + length / 2) % length - length / 2))
        return self._lane_at[1]

    def _way_left(self, x: float, y: float, gx: float, gy: float) -> float:
        """How far the robot still has to go to its slot (``goto_give_up``'s progress): on the outline lane, out to
        it, along it to the slot's place and in (round a concave payload, or the far side of any, the straight line
        to the slot grows while the robot goes round; on its way out to the lane from a cluster start, its place
        along the lane hardly moves); straight to the slot otherwise and once it has left the lane."""
        p = self.c.p
        straight = math.hypot(gx - x, gy - y)
        if not (p.lane == "outline" and p.lane_outline):
            return straight
        ring, _, ds = self._along_lane(x, y, gx, gy)
        if abs(ds) <= p.lane_join:
            return straight
        return ring.distance(Point(x, y)) + abs(ds) + ring.distance(Point(gx, gy))

    def _hold(self, s: Sensors) -> tuple[float, float]:
        c, p = self.c, self.c.p
        if s.pose is None:
            return 0.0, 0.0
        x, y, yaw = s.pose
        dx, dy = p.goal[0] - x, p.goal[1] - y
        dist = math.hypot(dx, dy)
        if dist < p.hold_band * p.goal_tolerance:
            return 0.0, 0.0
        to_goal = wrap(math.atan2(dy, dx) - yaw)
        if abs(to_goal) > p.goal_turn_first and dist > p.hold_turn_min:
            return c.motion.turn(to_goal)
        # small errors: creep forwards or backwards without turning round
        v = max(-p.hold_max_speed, min(p.hold_max_speed, p.hold_gain * dist * math.cos(to_goal)))
        return footbot.twist_to_wheels(v, p.turn_gain * wrap(to_goal if v >= 0 else to_goal + math.pi)
                                       * p.hold_turn_scale)

    def _hold_done(self, t: float) -> bool:
        """Every trusted live peer holds its slot (or is past it), or this robot has held for ``hold_timeout``."""
        c = self.c
        if t - c.since >= c.p.hold_timeout:
            return True
        peers = c.peers.trusted(t)
        return all(p.data is not None and p.data.state in (State.HOLD, State.READY, State.REFINE)
                   for p in peers.values())
