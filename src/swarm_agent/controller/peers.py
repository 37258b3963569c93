"""What one robot knows of the others, from its own sensors and their broadcasts: who was heard when and what they
said, the silent bodies still seen (``ghosts``), the peers whose motion no honest agent would show (``distrust``),
every robot's place as peers relay it (``relay``), and from all that its estimate of the support centroid. Pure."""
from __future__ import annotations

import functools
import itertools
import math
from dataclasses import dataclass
from typing import NamedTuple

from swarm_core import footbot
from swarm_core.sensors.range_and_bearing import BEACON, GOAL, Reading

from .. import protocol
from ..states import State
from .perception import P, Sensors, wrap
from .relay import Relay, world_position


@dataclass
class PeerParams:
    peer_timeout: float = P(2.0, "[s] a robot not heard for this long is no longer waited for")
    ghosts: bool = P(False, "remember where each peer was last heard (world frame, from the positioning sensor); a "
                            "peer silent for peer_timeout whose body the proximity ring still sees there is a dead "
                            "weight: its rays are not payload and it blocks the way; one no longer seen is "
                            "forgotten (needs the positioning sensor; docs/controller.md)")
    relay: bool = P(False, "broadcast its own world position and relay where the robots it knows of are (a few per "
                           "tick, with the age of that knowledge), and count the carriers it cannot hear in its "
                           "centroid estimate (needs the positioning sensor; for payloads wider than the 3 m "
                           "range-and-bearing)")
    relay_age: float = P(6.0, "[s] relayed knowledge older than this is not counted (a silent robot drops out)")
    witness_range: float = P(2.5, "[m] relay and replan: a robot is declared lost (and the declaration relayed) by a "
                                  "robot that has not heard it for peer_timeout although every place it can have "
                                  "reached since its freshest news (honest_speed times the news' age round where it "
                                  "was) lies within this distance: the range-and-bearing's 3 m less a margin for "
                                  "the readings' noise; silence alone is not a loss (docs/controller.md)")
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


_TRANSPORTING = (State.TRANSPORT, State.ARRIVED)
_BEACONS = frozenset((BEACON, GOAL))     # the emitters that are not robots
_STILL = (State.DONE, State.HOLD)        # a peer announcing these says it stands still


class Peer(NamedTuple):
    """A peer when last heard (immutable: made once per peer and tick, n² per tick across a swarm)."""
    heard: float
    range: float
    bearing: float
    data: protocol.PeerData | None


_PEER = functools.partial(tuple.__new__, Peer)      # a Peer from a 4-tuple, in C


class PeerModel:
    """One robot's knowledge of its peers. ``p`` is its controller's parameters (the controller keeps it current)."""

    def __init__(self, name: str, p):
        self.name = name
        self.p = p
        self.last_heard: dict[str, Peer] = {}     # every peer ever heard: when last, where, what it said
        self.ghosts: dict[str, tuple] = {}        # ``ghosts``: silent peers' bodies (world x, y) still seen there
        self._last_seen: dict[str, tuple] = {}    # ``ghosts``: where each peer was last heard (world x, y)
        self.ghost_now: tuple = ()                # this tick's readings of the ghosts (bodies in the way)
        self.ghosts_felt: set[str] = set()        # the ghosts within the proximity ring's reach this tick: bodies
        self.goal: Reading | None = None          # this tick's reading of the transport goal's beacon, if heard
        self.distrusted: set[str] = set()         # ``distrust``: peers whose motion no honest agent would show
        self._anchor: dict[str, tuple] = {}        # ``distrust``: name -> (t, x, y, still all along) of the window
        self.rogue: set[str] = set()              # ``distrust``: peers seen driving faster than any honest agent
        self.moving: dict[str, bool] = {}          # ``distrust``: faster than still_speed over the last window
        # ``relay``: every robot's place; with ``replan``, which robots are lost
        self.relay = Relay(name, p.relay_age, declare_lost=p.replan) if p.relay else None

    def observe(self, s: Sensors) -> tuple[Reading | None, list[Reading]]:
        """Take in this tick's readings (and, with ``relay``, ``ghosts`` and ``distrust``, what they tell of the
        peers): -> (the CoM beacon's reading, if heard; the other robots')."""
        beacon, robots = self.read(s)
        if self.relay is not None:
            self.relay.update(s.pose, s.t, robots, self.last_heard)
            self.relay.witness(s.pose, s.t, self.last_heard, self.p.peer_timeout, self.p.witness_range,
                               self.p.honest_speed)
        self.ghost_now = self.track_ghosts(s, robots) if self.p.ghosts else ()
        if self.p.distrust:
            self.check_claims(s, robots)
        return beacon, robots

    def read(self, s: Sensors) -> tuple[Reading | None, list[Reading]]:
        """This tick's readings -> (the CoM beacon's, the robots'), every robot heard remembered (``last_heard``).
        Built in C-level passes (comprehensions, ``zip``, ``map``, ``dict.update``), not one Python step per reading:
        a robot of a big swarm hears a hundred peers a tick (issue #26)."""
        rab = s.rab
        robots = [r for r in rab if r[0] not in _BEACONS]
        beacon = self.goal = None
        if len(robots) < len(rab):
            for r in rab:
                if r[0] == BEACON:
                    beacon = r
                elif r[0] == GOAL:
                    self.goal = r
        if robots:
            senders, ranges, bearings, data = zip(*robots)
            self.last_heard.update(zip(senders, map(_PEER, zip(itertools.repeat(s.t), ranges, bearings, map(
                protocol.decode_cached, map(bytes, [d[:4] for d in data]))))))
        return beacon, robots

    def live(self, t: float) -> dict[str, Peer]:
        return {n: p for n, p in self.last_heard.items() if t - p.heard <= self.p.peer_timeout}

    def trusted(self, t: float) -> dict[str, Peer]:
        """The live peers this robot believes (``distrust``): the ones it counts and waits for."""
        return {n: p for n, p in self.live(t).items() if n not in self.distrusted}

    def data(self, name: str) -> protocol.PeerData | None:
        """What peer ``name`` broadcast when last heard."""
        return self.last_heard[name].data

    # ---- ghosts -----------------------------------------------------------------------------------------------
    def track_ghosts(self, s: Sensors, robots) -> tuple:
        """``ghosts``: remember where every peer was last heard; a peer silent for ``peer_timeout`` becomes a ghost
        at that place, kept while the proximity ring agrees with a body there (a stopped robot) and forgotten as
        soon as a ray that should hit it sees further (a removed robot; :meth:`_ghost_fit`). -> this tick's
        readings of the ghosts (sender ``~name``, no data)."""
        self.ghosts_felt = set()
        if s.pose is None:
            return ()
        x, y, yaw = s.pose
        for r in robots:
            self._last_seen[r.sender] = world_position(s.pose, r)
            self.ghosts.pop(r.sender, None)
        for name, peer in self.last_heard.items():
            # (``relay``: a peer out of this robot's range that others still hear and relay is alive, not a body)
            if self.relay is not None and self.relay.alive(name, s.t, self.p.peer_timeout):
                self.ghosts.pop(name, None)
            elif name not in self.ghosts and name in self._last_seen and s.t - peer.heard > self.p.peer_timeout:
                self.ghosts[name] = self._last_seen[name]
        out = []
        for name, (gx, gy) in list(self.ghosts.items()):
            d = math.hypot(gx - x, gy - y)
            b = wrap(math.atan2(gy - y, gx - x) - yaw)
            d, felt = self._ghost_fit(d, b, s.proximity)
            if d is None:
                del self.ghosts[name], self._last_seen[name]
                continue
            if felt:
                self.ghosts_felt.add(name)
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

    def _ghost_fit(self, d: float, b: float, proximity) -> tuple[float | None, bool]:
        """A ghost's range checked against the proximity ring: None if the ring says the body is not there (more
        than half of the rays that should hit it read ``ghost_tolerance`` further or nothing: the robot was taken
        away; a place that would overlap this robot is checked at touching range); else the range, moved out by
        what the rays say (up to ``ghost_track``: a dead body pushed away). A body out of the ring's reach is kept
        as it is. -> (range or None, whether the ring's rays checked it)."""
        # a remembered place that overlaps this robot is off by the noise of the last reading, or the body was
        # pushed: it is checked where it would touch this robot (the rays forget it if nothing is there)
        d = max(d, 2 * footbot.RADIUS)
        rays = self._ghost_rays(d, b, proximity)
        if not rays:
            return d, False
        seen = sorted(m - hit for hit, m in rays if math.isfinite(m))
        if seen:
            shift = seen[len(seen) // 2]
            if 0.0 < shift <= self.p.ghost_track:
                d += shift
                rays = self._ghost_rays(d, b, proximity)
        farther = sum(m > hit + self.p.ghost_tolerance for hit, m in rays)
        return (d if 2 * farther <= len(rays) else None), True

    # ---- distrust ---------------------------------------------------------------------------------------------
    def check_claims(self, s: Sensors, robots) -> None:
        """``distrust``: measure each heard peer's speed over ``distrust_window`` (its world position from this
        robot's pose and its range-and-bearing reading) and distrust it for the rest of the run if no honest agent
        would move so: faster than ``honest_speed``, or faster than ``still_speed`` while announcing DONE or HOLD
        all along (a liar announcing DONE while it drives, a dragger). A peer announcing TRANSPORT or ARRIVED
        moves with the payload by design and is not judged by its speed. A distrusted peer is waited for no more; one
        that drove faster than ``honest_speed`` (a dragger) is never counted in the centroid estimate again, one
        that only lied about standing still is counted while it stands still (a liar that carries)."""
        if s.pose is None:
            return
        for r in robots:
            px, py = world_position(s.pose, r)
            data = self.last_heard[r.sender].data
            state = None if data is None else data.state
            if state in _TRANSPORTING:                     # it moves with the payload: no speed to judge
                self._anchor.pop(r.sender, None)
                continue
            still = state in _STILL
            t0, x0, y0, still0 = self._anchor.get(r.sender, (s.t, px, py, still))
            still0 = still0 and still
            if s.t - t0 >= self.p.distrust_window - 1e-9:
                v = math.hypot(px - x0, py - y0) / (s.t - t0)
                self.moving[r.sender] = v > self.p.still_speed
                if v > self.p.honest_speed:
                    self.rogue.add(r.sender)
                if v > self.p.honest_speed or (still0 and v > self.p.still_speed):
                    self.distrusted.add(r.sender)
                t0, x0, y0, still0 = s.t, px, py, still
            self._anchor[r.sender] = (t0, x0, y0, still0)

    # ---- the support, as this robot estimates it ----------------------------------------------------------------
    def centroid_error(self, beacon, robots, contact: bool, pose, now: float) -> tuple[float, float, float]:
        """Support-centroid error estimated on board: mean position of the robots touching the payload (this one
        included, at the origin, when ``contact``) minus the beacon position, in base_link. -> (ex, ey, |e|)."""
        xs, ys = [0.0] if contact else [], [0.0] if contact else []
        for r in robots:
            peer = self.last_heard.get(r.sender)
            if peer and peer.data and peer.data.contact and r.sender not in self.rogue and not (
                    r.sender in self.distrusted and self.moving.get(r.sender, True)):
                xs.append(r.range * math.cos(r.bearing))
                ys.append(r.range * math.sin(r.bearing))
        # the carriers it cannot hear, as peers relay them. A ghost out of the ring's reach is only a peer this robot
        # no longer hears (in a big swarm most are alive beyond range, their relayed news 2-3 s old): the relay's
        # age drops it if it is dead; a ghost the ring feels is a dead body beside this robot, not counted
        if self.relay is not None and pose is not None:
            for bx, by in self.relay.unheard_carriers(pose, now, self.rogue | self.distrusted | self.ghosts_felt):
                xs.append(bx)
                ys.append(by)
        if not xs or beacon is None:
            return 0.0, 0.0, float("nan")
        ex = sum(xs) / len(xs) - beacon.range * math.cos(beacon.bearing)
        ey = sum(ys) / len(ys) - beacon.range * math.sin(beacon.bearing)
        return ex, ey, math.hypot(ex, ey)
