"""Reading recorded runs (pure: the mcap library and mcap-ros2-support's decoder, no rclpy).

:func:`summary` is the one place run metrics are computed from a bag: the launcher, ``swarm-replay --summary`` and
the experiments all call it. The per-tick metrics themselves (CoM error, viability, load shares) were computed by the
simulator with :mod:`swarm_core.support` and are read back, not recomputed.
"""
from __future__ import annotations

import json
import math
import struct
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from mcap.exceptions import McapError
from mcap.reader import NonSeekingReader, make_reader
from mcap_ros2.decoder import DecoderFactory

from swarm_agent.states import State
from swarm_core import invariants, support, timeline, transport
from swarm_core.run import brief
from swarm_core.units import stamp_to_s


class BagError(RuntimeError):
    pass


def iter_messages(path, topics=None, decode=True):
    """Yield (topic, schema name, log_time ns, publish_time ns, message or raw bytes) in log-time order.

    ``decode``: True decodes every yielded message, False none, or a set of topics to decode (others stay bytes).
    A finished bag is read through its index, in log-time order; a bag whose writer was killed is streamed in file
    order up to its last whole chunk.
    Decoding uses mcap-ros2-support, one decoder per schema, built only for the topics decoded (it cannot parse
    every schema: service event types, for one)."""
    path = Path(path)
    if not path.is_file():
        raise BagError(f"no bag at {path}")
    factory = DecoderFactory()
    decoders = {}

    def value(schema, channel, msg):
        if decode is False or (decode is not True and channel.topic not in decode):
            return msg.data
        dec = decoders.get(channel.id)
        if dec is None:
            dec = decoders[channel.id] = factory.decoder_for(channel.message_encoding, schema)
        return dec(msg.data)

    with open(path, "rb") as f:
        try:
            indexed = make_reader(f).get_summary() is not None
        except (McapError, EOFError, ValueError, AssertionError):
            indexed = False
        f.seek(0)
        if indexed:
            records = make_reader(f).iter_messages(topics=topics, log_time_order=True)
        else:
            # file order: sorting would read to the end first, and a damaged tail would lose everything
            records = NonSeekingReader(f, validate_crcs=False).iter_messages(topics=topics, log_time_order=False)
        try:
            for schema, channel, msg in records:
                yield channel.topic, schema.name if schema else "", msg.log_time, msg.publish_time, \
                    value(schema, channel, msg)
        except (McapError, EOFError, ValueError, AssertionError, struct.error):
            return   # the truncated tail of a killed recording


def metadata(path) -> dict:
    try:
        with open(path, "rb") as f:
            reader = make_reader(f)
            return {m.name: dict(m.metadata) for m in reader.iter_metadata()}
    except (McapError, EOFError, ValueError, AssertionError, OSError):
        return {}


@dataclass
class RunData:
    """The time series of one run, from /swarm/state, /swarm/status and the latched payload topics."""
    t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    com_error: np.ndarray = field(default_factory=lambda: np.zeros(0))
    viable: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    live_com_error: np.ndarray = field(default_factory=lambda: np.zeros(0))   # the paper's metric (timeline)
    live_viable: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    wall: np.ndarray = field(default_factory=lambda: np.zeros(0))
    final: object = None          # the last SwarmState
    first: object = None          # the first SwarmState
    states: list = field(default_factory=list)   # every SwarmState (for animations)
    polygon: np.ndarray | None = None            # payload outline, payload frame
    disperse_t: float = float("nan")
    counts: dict = field(default_factory=dict)
    ticks: list = field(default_factory=list)    # /swarm/state ticks in the order they were recorded
    events: list = field(default_factory=list)   # /swarm/events: faults and agent failures, as dicts
    com: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))   # the CoM in the world, per /swarm/state
    yaw: np.ndarray = field(default_factory=lambda: np.zeros(0))        # the payload's yaw, per /swarm/state
    forces: dict = field(default_factory=dict)   # /swarm/forces (transport runs): sim time -> (force, gripped)
    goals: list = field(default_factory=list)    # the goals the beacon showed, in order


def load_run(path, keep_states=False) -> RunData:
    d = RunData()
    t, err, via, wall, lerr, lvia, com, yaw = [], [], [], [], [], [], [], []
    wanted = {"/swarm/state", "/swarm/status", "/payload/polygon", "/swarm/events", "/swarm/forces"}
    for topic, _, _log_t, pub_t, m in iter_messages(path, decode=wanted):
        d.counts[topic] = d.counts.get(topic, 0) + 1
        if topic == "/swarm/state":
            t.append(stamp_to_s(m.header.stamp.sec, m.header.stamp.nanosec))
            err.append(m.com_error)
            via.append(bool(m.viable))
            lerr.append(m.live_com_error)
            lvia.append(bool(getattr(m, "live_viable", False)))
            wall.append(pub_t * 1e-9)
            com.append((m.com.x, m.com.y))
            yaw.append(m.payload_pose.theta)
            d.ticks.append(int(m.tick))
            if d.first is None:
                d.first = m
            d.final = m
            if keep_states:
                d.states.append(m)
        elif topic == "/swarm/status":
            if m.state == State.DISPERSE and not math.isfinite(d.disperse_t):
                d.disperse_t = stamp_to_s(m.header.stamp.sec, m.header.stamp.nanosec)
        elif topic == "/swarm/events":
            d.events.append({"t": stamp_to_s(m.header.stamp.sec, m.header.stamp.nanosec), "tick": int(m.tick),
                             "robot": m.robot, "kind": m.kind, "detail": m.detail})
        elif topic == "/swarm/forces":
            d.forces[stamp_to_s(m.header.stamp.sec, m.header.stamp.nanosec)] = (np.asarray(m.force, float),
                                                                                np.asarray(m.gripped, bool))
            if not d.goals or d.goals[-1] != (m.goal.x, m.goal.y):
                d.goals.append((m.goal.x, m.goal.y))
        elif topic == "/payload/polygon":
            d.polygon = np.array([[p.x, p.y] for p in m.polygon.points])
    order = np.argsort(t, kind="stable")
    d.t, d.com_error, d.viable, d.wall, d.live_com_error, d.live_viable, d.yaw = (
        np.asarray(x)[order] for x in (t, err, via, wall, lerr, lvia, yaw))
    d.com = np.asarray(com, float).reshape(-1, 2)[order]
    d.viable = d.viable.astype(bool)
    d.live_viable = d.live_viable.astype(bool)
    return d


def transport_series(d: RunData, n: int):
    """(forces, gripped), one row per /swarm/state of ``d`` (zeros where no /swarm/forces came with it), or None for
    a run without a goal."""
    if not d.forces:
        return None
    none = (np.zeros(n), np.zeros(n, bool))
    rows = [d.forces.get(float(t), none) for t in d.t]
    return np.array([r[0] for r in rows]), np.array([r[1] for r in rows])


def transport_summary(d: RunData, names, series) -> dict:
    """The transport's metrics (:mod:`swarm_core.transport`, as the offline loop gives them) from /swarm/forces and
    /swarm/state (``series``: :func:`transport_series`); {} for a run without a goal."""
    if series is None:
        return {}
    forces, gripped = series
    k = transport.start_index(gripped)
    start_error = float(d.live_com_error[k]) if k is not None else math.nan
    m = transport.metrics(d.t, d.com, d.yaw, forces, gripped, d.goals, start_error)
    return transport.named(m, list(names))


def tick_continuity(ticks) -> tuple[int, int]:
    """(gaps: ticks skipped, repeats: ticks at or before the one before them) in a recorded tick sequence."""
    gaps = sum(max(0, b - a - 1) for a, b in zip(ticks, ticks[1:]))
    repeats = sum(1 for a, b in zip(ticks, ticks[1:]) if b <= a)
    return gaps, repeats


def _run_info(meta: dict) -> dict:
    try:
        run = json.loads(meta.get("run") or "{}")
    except ValueError:
        run = {}
    return run if isinstance(run, dict) else {}


def _expected_last_tick(run: dict, meta: dict):
    """The last tick of a run that completed its duration (from the launcher's options and the simulator's recorded
    tick rate); None when unknown (no launcher, no duration)."""
    try:
        duration = float(run.get("duration") or 0)
        params = json.loads(meta.get("parameters") or "{}")
        rate = float(params.get("/swarm_sim", {}).get("tick_rate", 10.0))
    except (TypeError, ValueError):
        return None
    return round(duration * rate) if duration > 0 and meta.get("end_reason") == "completed" else None


def live_mask(state) -> list:
    """Per robot of a SwarmState: live (on the field, driven by its honest agent): each of them should carry."""
    if len(getattr(state, "status", ())):
        return [x == 0 for x in state.status]                 # SwarmState.ACTIVE
    return [not x for x in state.failed]                      # (bags from before SwarmState.status)


def summary(path) -> dict:
    """The run's metrics from the bag alone: one flat JSON-ready object (provenance at the top level)."""
    d = load_run(path)
    if d.final is None:
        raise BagError(f"{path}: no /swarm/state messages (was the simulator running while recording?)")
    f = d.final
    contact = np.asarray(f.contact, bool)
    shares = np.asarray(f.load_shares, float)
    p0, p1 = d.first.payload_pose, f.payload_pose
    span_wall = float(d.wall[-1] - d.wall[0]) if len(d.wall) > 1 else float("nan")
    span_sim = float(d.t[-1] - d.t[0]) if len(d.t) > 1 else 0.0
    meta = metadata(path).get("swarm_run", {})
    run = _run_info(meta)
    failed = [r for r, x in zip(f.robots, f.failed) if x]
    gaps, repeats = tick_continuity(d.ticks)
    # the payload's CoM in the world frame at the first and last tick (the frame's origin is not the CoM); in a
    # transport run, at the tick the transport began (before it, nothing should move the payload)
    series = transport_series(d, len(f.robots))
    k = None if series is None else transport.start_index(series[1])
    if k is None:
        moved = float(math.hypot(f.com.x - d.first.com.x, f.com.y - d.first.com.y))
        turned = invariants.rotation(p0.theta, p1.theta)
    else:
        moved = float(math.hypot(*(d.com[k] - d.com[0])))
        turned = invariants.rotation(float(d.yaw[0]), float(d.yaw[k]))
    live = live_mask(f)
    idle = [r for r, x, c in zip(f.robots, live, contact) if x and not c]
    expected = _expected_last_tick(run, meta)
    end_reason = meta.get("end_reason", "unknown (no end recorded: the recorder was killed, or an older bag)")
    return {
        "bag": str(path),
        "robots": len(f.robots),
        "duration_s": float(d.t[-1]),
        "ticks": int(f.tick),
        "dispersion_start_s": None if not math.isfinite(d.disperse_t) else d.disperse_t,
        # the carriers' metrics (this project's criterion) and the paper's (live_: every live robot)
        **timeline.both(d.t, d.com_error, d.viable, d.live_com_error, d.live_viable, d.disperse_t),
        "final_stability_margin_m": None if not math.isfinite(f.stability_margin) else float(f.stability_margin),
        "robots_in_contact": int(contact.sum()),
        "final_load_shares": {r: float(s) for r, s, c in zip(f.robots, shares, contact) if c},
        "load_share_spread": support.load_spread(shares[contact]) if contact.any() else None,
        "payload_drift_m": moved,
        "payload_rotation_rad": turned,
        "payload_moved": invariants.drift_exceeded(moved, turned),
        "live_not_carrying": idle,
        "failed_robots": failed,
        "live_robots": int(sum(live)),
        "events": d.events,
        "real_time_factor": span_sim / span_wall if span_wall and span_wall > 0 else None,
        "message_counts": dict(sorted(d.counts.items())),
        "end_reason": end_reason,
        "tick_gaps": gaps,
        "tick_repeats": repeats,
        "complete": end_reason == "completed" and gaps == 0 and repeats == 0 and d.ticks[:1] == [0]
        and (expected is None or (d.ticks and max(d.ticks) == expected)),
        "missing_end_ticks": None if expected is None or not d.ticks else max(0, expected - max(d.ticks)),
        "missing_start_ticks": min(d.ticks) if d.ticks else None,
        **transport_summary(d, f.robots, series),
        "method": run.get("method"),
        "dispersion": run.get("dispersion"),
        "placement": run.get("placement"),
        "payload": run.get("payload") or run.get("shape"),
        "seed": run.get("seed"),
        "domain_id": run.get("domain_id"),
        "command": run.get("command"),
        "version": run.get("version"),
        "nodes_with_parameters": len(json.loads(meta.get("parameters") or "{}")),
    }


def format_transport(s: dict) -> str:
    """The transport's line of the summary."""
    gx, gy = s["goal"]
    err = s.get("transport_start_com_error_m")
    where = (f"reached in {s['time_to_goal_s']:.1f} s" if s["goal_reached"] else
             f"NOT reached: {s['final_goal_distance_m']:.2f} m away at the end")
    forces = list(s["mean_force_n"].values())
    per_m = s.get("rotation_deg_per_m")
    spread = s.get("force_spread")
    return (f"  transport        from {s['transport_start_s']:.1f} s (CoM error over every live robot "
            f"{'-' if err is None else f'{err * 1000:.1f} mm'}), {s['robots_gripping']} gripping: goal "
            f"({gx:.2f}, {gy:.2f}) {where}; path error max {s['path_error_max_m'] * 1000:.1f} mm, turned "
            f"{s['rotation_deg']:.1f} deg ({'-' if per_m is None else f'{per_m:.2f}'} deg/m over "
            f"{s['travelled_m']:.2f} m); force per robot {min(forces, default=0):.1f}-{max(forces, default=0):.1f} N "
            f"(spread {'-' if spread is None else f'{spread:.3f}'}), total {s['mean_total_force_n']:.1f} N")


def format_summary(s: dict) -> str:
    """The summary as a few lines for people."""
    def f(x, unit="s", scale=1.0):
        return "never" if x is None else f"{x * scale:.2f} {unit}"
    def nosup(x, unit, scale):      # an undefined CoM error: no robot touches the payload then
        return "- (no support)" if x is None else f(x, unit, scale)
    def at30(key):
        return "- (shorter run)" if s["duration_s"] < timeline.PAPER_CHECK_S else nosup(s[key], "cm", 100)
    shares = ", ".join(f"{r} {v:.3f}" for r, v in s["final_load_shares"].items())
    spread = "-" if s["load_share_spread"] is None else f"{s['load_share_spread']:.4f}"
    rtf = s["real_time_factor"]
    lines = [
        "summary (from the bag):",
        f"  time to viable   {f(s['time_to_viable_s'])} (after dispersion starts: {f(s['viable_after_dispersion_s'])})",
        f"  CoM error        {at30('com_error_30s_m')} at 30 s, {nosup(s['final_com_error_m'], 'cm', 100)} at "
        f"the end; within 1 cm from {f(s['settled_1cm_s'])} on (robots carrying)",
        f"  paper's metric   viable {f(s['live_time_to_viable_s'])}; {at30('live_com_error_30s_m')} at 30 s, "
        f"{nosup(s['final_live_com_error_m'], 'cm', 100)} at the end; within 1 cm from "
        f"{f(s['live_settled_1cm_s'])} on (every live robot, touching or not)",
        f"  load shares      {shares or '-'} (spread {spread})",
    ]
    if s.get("live_not_carrying"):
        lines.append(f"  NOT CARRYING     {brief(s['live_not_carrying'])}: live but not touching the payload; CoM "
                     f"error over every live robot {nosup(s.get('final_live_com_error_m'), 'cm', 100)}")
    if s.get("payload_moved"):
        lines.append(f"  WARNING          the payload moved {s['payload_drift_m'] * 1000:.1f} mm and turned "
                     f"{math.degrees(s['payload_rotation_rad']):.1f} deg while nothing should move it "
                     "(pushed past its ground friction, or a physics error)")
    if s["failed_robots"]:
        lines.append(f"  failed robots    {brief(s['failed_robots'])} ({s['live_robots']} of {s['robots']} live)")
    for e in s["events"]:
        lines.append(f"  event            t {e['t']:.1f} s: {e['robot']} {e['kind']}"
                     + (f" ({e['detail']})" if e["kind"] in ("agent_failure", "transport_too_weak") else ""))
    lines.append(f"  ended            {s['end_reason']}" + ("" if s["complete"] else
                 f" (INCOMPLETE run: {s['tick_gaps']} ticks missing, {s['tick_repeats']} repeated"
                 + (f", the first {s['missing_start_ticks']} not recorded" if s.get("missing_start_ticks") else "")
                 + (f", the last {s['missing_end_ticks']} not recorded" if s.get("missing_end_ticks") else "") + ")"))
    if s.get("transport_start_s") is not None:
        lines.append(format_transport(s))
    elif "transport_start_s" in s:
        lines.append("  transport        never began (no robot gripped the payload)")
    lines += [f"  real-time factor {'-' if rtf is None else f'{rtf:.1f}x'}; payload drift "
              f"{s['payload_drift_m'] * 1000:.1f} mm" + (" (before the transport)" if s.get("transport_start_s")
                                                          is not None else ""),
              f"  bag              {s['bag']}"]
    return "\n".join(lines)
