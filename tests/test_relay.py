"""Every live robot carries, and knows of the carriers it cannot hear (issue #24, items 5 and 7): the close-in of a
robot off the payload, the relay of world positions, pure (no DDS)."""
import math

import numpy as np
import pytest

from swarm_agent import protocol
from swarm_agent.controller import Controller, Params, Sensors
from swarm_core.sensors.range_and_bearing import BEACON, Reading


def test_relay_bytes_round_trip_within_the_foot_bots_64():
    entries = [(3, True, 1.25, -0.5, 0.3), (12, False, -2.0, 4.0, 5.95), (7, True, 0.0, 0.0, 0.0), (40, True, 1, 2, 30)]
    data = protocol.encode(5, 1, True, True) + protocol.encode_relay((0.5, -0.25), entries)
    assert len(data) <= 64 and protocol.decode(data[:4]).contact
    own, got = protocol.decode_relay(data)
    assert own == pytest.approx((0.5, -0.25))
    assert [(i, c) for i, c, *_ in got] == [(3, True), (12, False), (7, True), (40, True)]
    assert [a for *_, a in got] == pytest.approx([0.3, 6.0, 0.0, 25.4])          # ages rounded up, capped
    assert all(a >= e[4] or a == 25.4 for a, e in zip([a for *_, a in got], entries))
    assert protocol.decode_relay(protocol.encode(5, 1, True, True)) is None


def _sensors(t, pose, rab, proximity=None):
    return Sensors(t, proximity=proximity or [0.0] * 24, rab=rab, pose=pose)


def test_a_relayed_carrier_counts_in_the_estimate_and_drops_out_when_its_news_gets_old():
    """fb0 at the origin hears fb1 (1 m ahead) and the beacon (0.5 m ahead); fb1 relays fb2, a carrier 4 m away that
    fb0 cannot hear: fb0's centroid of (fb0, fb1, fb2) counts it, until the news is older than relay_age."""
    c = Controller("fb0", Params(relay=True, num_robots=3, ghosts=True))
    c.contact = True
    fb1 = protocol.encode(5, 0, True, True) + protocol.encode_relay((1.0, 0.0), [(2, True, 4.0, 0.0, 0.2)])
    rab = [Reading("fb1", 1.0, 0.0, fb1), Reading(BEACON, 0.5, 0.0, b"")]
    for k in range(3):
        c.step(_sensors(0.1 * k, (0.0, 0.0, 0.0), rab))
    beacon, robots = rab[1], rab[:1]
    c.contact = True                  # (no proximity rays here: the estimate counts fb0 as a carrier by hand)
    ex, ey, _ = c.centroid_error(beacon, robots)
    assert ex == pytest.approx((0.0 + 1.0 + 4.0) / 3 - 0.5, abs=1e-5) and ey == pytest.approx(0.0, abs=1e-6)
    assert "fb2" not in c.peers.ghosts
    stale = protocol.encode(5, 0, True, True) + protocol.encode_relay((1.0, 0.0), [(2, True, 4.0, 0.0, 20.0)])
    c2 = Controller("fb0", Params(relay=True, num_robots=3))
    c2.step(_sensors(0.0, (0.0, 0.0, 0.0), [Reading("fb1", 1.0, 0.0, stale), rab[1]]))
    c2.contact = True
    ex2, _, _ = c2.centroid_error(rab[1], rab[:1])
    assert ex2 == pytest.approx((0.0 + 1.0) / 2 - 0.5, abs=1e-6)      # too old: not counted


def test_a_carrier_gone_out_of_hearing_still_counts_while_its_relayed_news_is_fresh():
    """80 robots round a 6.5 m tray: most carriers are beyond a robot's 3 m hearing, their relayed news 2-3 s old,
    older than peer_timeout. fb0 heard fb1 (a carrier 1 m ahead) at t=0, then only fb2, which relays fb1 2.5 s old:
    fb1 is a ghost to fb0 (silent, its news older than peer_timeout) but out of the ring's reach, so it still counts
    in fb0's centroid. Before: every such ghost was left out, and each robot's estimate leant towards its own side
    (0.5 m rms off the true error at 80 robots; the 80-robot runs ended 0.3 m off)."""
    c = Controller("fb0", Params(relay=True, num_robots=3, ghosts=True))
    beacon = Reading(BEACON, 0.5, 0.0, b"")
    fb1 = protocol.encode(5, 0, True, True) + protocol.encode_relay((1.0, 0.0), [])
    c.step(_sensors(0.0, (0.0, 0.0, 0.0), [Reading("fb1", 1.0, 0.0, fb1), beacon]))
    t = 0.0
    for _ in range(30):
        t += 0.1
        fb2 = protocol.encode(5, 0, True, True) + protocol.encode_relay((0.0, 1.0), [(1, True, 1.0, 0.0, 2.5)])
        c.step(_sensors(t, (0.0, 0.0, 0.0), [Reading("fb2", 1.0, math.pi / 2, fb2), beacon]))
    assert "fb1" in c.peers.ghosts            # silent to fb0, its news older than peer_timeout: a ghost, far off
    c.contact = True
    ex, ey, _ = c.centroid_error(beacon, [Reading("fb2", 1.0, math.pi / 2, fb2)])
    assert (ex, ey) == pytest.approx(((0.0 + 0.0 + 1.0) / 3 - 0.5, (0.0 + 1.0 + 0.0) / 3), abs=1e-5)


def test_relayed_news_never_gets_fresher_hop_by_hop():
    """Two robots that relay a silent third to each other: its age only grows (rounded up, plus the tick the bytes
    take to arrive), so it drops out after relay_age instead of being kept alive by the relay itself."""
    a, b = Controller("fb0", Params(relay=True)), Controller("fb1", Params(relay=True))
    a.peers.relay.known["fb2"] = (3.0, 0.0, True, 0.0)
    b.peers.relay.known["fb2"] = (3.0, 0.0, True, 0.0)
    t = 0.0
    for _ in range(100):
        t += 0.1
        for me, other, x in ((a, b, 0.0), (b, a, 1.0)):
            data = other.broadcast() if other.pose is not None else b""
            me.step(_sensors(t, (x, 0.0, 0.0), [Reading(other.name, 1.0, 0.0 if x == 0 else math.pi, data)]))
    assert a.peers.relay.known["fb2"][3] <= 0.0 + 1e-9 and b.peers.relay.known["fb2"][3] <= 0.0 + 1e-9


def test_every_live_robot_carries_after_a_neighbour_dies():
    """Peanut, 10 robots, potential-refine, fb3 stops at 20 s, seed 1: a neighbour ended 2.7 cm off the payload,
    wedged beside the dead body, carrying nothing (the carriers' error 1.6 mm, 54 mm over all live robots)."""
    from swarm_core.payload import preset
    from swarm_studies import offline
    r = offline.run(preset("peanut"), 10, 90.0, seed=1, method="potential-refine", fault_specs=["fb3:stop@20"])
    g = r.world.state()
    idle = [n for n, live, c in zip(g.names, g.live, g.contact) if live and not c]
    assert not idle and g.live_com_error <= 0.005, (idle, g.live_com_error)
    assert np.isclose(g.live_com_error, g.com_error)


def _planned(name: str, n: int) -> Controller:
    """A planned robot (hybrid's relay and replan) of an ``n``-robot plan."""
    c = Controller(name, Params(goal=(0.6, 0.0), replan=True, relay=True, num_robots=n))
    c.plan_roster = frozenset(f"fb{i}" for i in range(n))
    return c


_HOLD = protocol.encode(5, 0, False, True)
_BEACON = Reading(BEACON, 0.5, 0.0, b"")


def _silent_for(n: int, silent: float, at: float):
    """fb0 of an ``n``-robot plan stands at (0.6, 0) hearing fb1; it heard fb5 at t = 0, ``at`` m away, then never
    again; every other robot of the plan stays fresh in its relay, 2.9 m off (beyond hearing). -> the controller
    after ``silent`` s."""
    c = _planned("fb0", n)
    for k in range(int(round(silent * 10)) + 1):
        t = 0.1 * k
        for i in range(2, n):
            if i != 5:
                c.peers.relay.known[f"fb{i}"] = (0.6, 2.9, True, t)
        heard = [Reading("fb1", 0.4, 0.0, _HOLD)] + ([Reading("fb5", at, 0.0, _HOLD)] if k == 0 else [])
        c.step(_sensors(t, (0.6, 0.0, 0.0), [_BEACON, *heard]))
    return c


def test_silence_alone_never_makes_a_robot_of_the_plan_lost():
    """80 robots on the machine base at x2.5: the cluster start splits the swarm both ways round its 7 m faces, and
    from about 60 s groups of 22 and 58 robots heard nothing of each other for a minute (news 14.5-16.7 s old). Each
    took the other for dead and re-planned for itself: 74 plans by 140 s, in a run where nobody died. A robot last
    heard 2.8 m off (it went on out of hearing) is not lost however long it stays silent."""
    c = _silent_for(80, 60.0, 2.8)
    assert c.replan_request is None and not c.peers.relay.lost


def test_a_robot_silent_where_it_would_be_heard_is_lost_and_the_loss_travels():
    """fb5 falls silent 0.4 m from fb0 (it died there): fb0 declares it lost after peer_timeout and asks for a plan
    without it; fb9, 4 m away, never heard fb5, hears fb0's declaration (relayed within a turn of its round robin)
    and asks for the same roster, whichever robots each hears."""
    c = _silent_for(10, 1.9, 0.4)
    assert c.replan_request is None
    c = _silent_for(10, 2.1, 0.4)
    assert "fb5" in c.peers.relay.lost and c.replan_request == tuple(f"fb{i}" for i in range(10) if i != 5)
    far = _planned("fb9", 10)
    for k in range(5):                      # a turn: the 9 robots fb0 relays, 4 a tick
        t = 2.2 + 0.1 * k
        c.step(_sensors(t, (0.6, 0.0, 0.0), [_BEACON, Reading("fb1", 0.4, 0.0, _HOLD)]))
        far.step(_sensors(t, (4.6, 0.0, math.pi), [Reading("fb0", 4.0, 0.0, c.broadcast())]))
    assert far.replan_request == c.replan_request


def test_a_lost_robot_heard_again_is_no_longer_lost():
    c = _silent_for(10, 2.5, 0.4)
    assert "fb5" in c.peers.relay.lost
    c.step(_sensors(2.6, (0.6, 0.0, 0.0), [_BEACON, Reading("fb5", 0.4, 0.0, _HOLD)]))
    assert "fb5" not in c.peers.relay.lost and "fb5" in c.peers.relay.known


def test_lost_declarations_round_trip_and_ages_stay_below_the_marker():
    data = protocol.encode(5, 1, True, True) + protocol.encode_relay((0.5, -0.25), [(3, False, 1.0, 2.0, math.inf),
                                                                                    (4, True, 1.0, 2.0, 99.0)])
    _, got = protocol.decode_relay(data)
    assert got[0][4] == math.inf and got[1][4] == pytest.approx(25.4)
