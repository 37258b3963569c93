"""The launcher's live view: a progress line while the run goes (from ``/swarm/state`` and ``/swarm/status``),
which child died, and the summary at the end (from the bag, or from the last state when nothing is recorded)."""
from __future__ import annotations

import json
import math
import signal
import sys
import time
from dataclasses import dataclass, field


@dataclass
class Live:
    t: float = 0.0
    wall0: float = 0.0
    t0: float | None = None
    com_error: float = float("nan")
    viable: bool = False
    failed: list = field(default_factory=list)
    active: list | None = None     # robots on the field and driven by their agents (None before the first state)
    status: dict = field(default_factory=dict)     # robot -> its latest AgentStatus, as of the last refresh
    status_raw: dict = field(default_factory=dict)  # robot -> its latest AgentStatus as received, not yet decoded
    last_state: object = None
    end_reason: str = ""
    raw: bytes | None = None       # the latest /swarm/state as received (decoded only when it is read: refresh)
    decoded: bytes | None = None

    def heard_status(self, raw: bytes) -> None:
        """A heartbeat (one a second per robot): only its robot is read now, the rest when a progress line needs it
        (:meth:`refresh`). Bytes that are no AgentStatus are dropped."""
        from swarm_core import cdr
        try:
            self.status_raw[cdr.agent_status_robot(raw)] = raw
        except cdr.CdrError:
            pass

    def refresh(self) -> None:
        """Decode the latest /swarm/state and each robot's latest /swarm/status into the fields the progress line
        and the summary read."""
        from rclpy.serialization import deserialize_message
        from swarm_msgs.msg import AgentStatus, SwarmState
        if self.status_raw:
            raw, self.status_raw = self.status_raw, {}
            self.status.update((robot, deserialize_message(b, AgentStatus)) for robot, b in raw.items())
        if self.raw is None or self.raw is self.decoded:
            return

        from swarm_bags.bag import live_mask
        m = deserialize_message(self.raw, SwarmState)
        self.decoded = self.raw
        self.last_state = m
        self.com_error, self.viable = m.com_error, m.viable
        self.failed = [r for r, f in zip(m.robots, m.failed) if f]
        self.active = [r for r, x in zip(m.robots, live_mask(m)) if x]
    printed_at: float = -math.inf  # sim time of the last non-TTY progress line


def watch(node, supervisor, sim, opts, stop_requested) -> tuple[int, Live]:
    """Spin ``node`` until the simulator exits, an essential child dies or ``stop_requested()`` returns a signal;
    print progress meanwhile. -> (exit code so far, what was seen)."""
    import rclpy
    from rclpy.task import Future
    from swarm_msgs.msg import AgentStatus, SwarmState

    from swarm_core import cdr
    from swarm_ros_util import RELIABLE, make_executor
    live = Live(wall0=time.monotonic())

    def on_state(raw):
        # every tick: only the stamp; the whole state is decoded when a progress line or the summary reads it
        live.raw = raw
        sec, nanosec = cdr.header_stamp(raw)
        live.t = sec + nanosec * 1e-9
        if live.t0 is None:
            live.t0, live.wall0 = live.t, time.monotonic()
            live.refresh()

    node.create_subscription(SwarmState, "/swarm/state", on_state, RELIABLE, raw=True)
    node.create_subscription(AgentStatus, "/swarm/status", live.heard_status, RELIABLE, raw=True)
    # the events executor, in slices of 0.1 s: one spin_once per message of a SingleThreadedExecutor, and the
    # child checks after each, cost the launcher 3.7 ms of CPU a tick at 50 robots (py-spy: its wait set)
    ex = make_executor("events")
    ex.add_node(node)
    never = Future()
    tty = sys.stdout.isatty() and not opts.quiet
    last_print = 0.0
    reported = set()
    code = 0
    started = time.monotonic()
    # the simulator waits startup_timeout for its agents, then starts with the ones it has: allow that and a margin
    first_state_by = started + opts.startup_timeout + 30.0
    while True:
        sig = None
        try:
            ex.spin_until_future_complete(never, timeout_sec=0.1)
        except rclpy.executors.ExternalShutdownException:
            sig = signal.SIGINT
        sig = stop_requested() or sig
        if sig:
            code = 130 if sig == signal.SIGINT else 143
            live.end_reason = f"interrupted ({signal.Signals(sig).name})"
            print(f"\n{signal.Signals(sig).name}: stopping the run")
            break
        for c in supervisor.config_errors():
            # a node that stops on a bad parameter or payload fails the run at once
            live.end_reason = f"configuration error in {c.name}"
            print(f"\nerror: {c.name}: {supervisor.error_line(c).removeprefix('error: ')}", file=sys.stderr)
            return 2, live
        for c in supervisor.dead():
            if c.name in reported or c is sim:
                continue
            reported.add(c.name)
            what = "error" if c.essential else "warning"
            print(f"\n{what}: {c.name} died (exit {c.proc.returncode}); its last lines:\n{c.tail()}")
            if c.essential:
                code = 3
                live.end_reason = f"node failure: {c.name} (exit {c.proc.returncode})"
        if code:
            break
        if sim.proc.poll() is not None:
            if sim.proc.returncode != 0:
                print(f"\nerror: the simulator exited with {sim.proc.returncode}; last lines:\n{sim.tail(12)}")
                code = 3
                live.end_reason = f"node failure: sim (exit {sim.proc.returncode})"
            else:
                live.end_reason = "completed"
            break
        now = time.monotonic()
        if live.t0 is None and now > first_state_by:
            print(f"\nerror: no /swarm/state within {first_state_by - started:.0f} s: the graph did not come up "
                  f"(logs: {supervisor.logs})", file=sys.stderr)
            live.end_reason = "startup timeout"
            code = 3
            break
        if tty and now - last_print > 0.25:
            last_print = now
            live.refresh()
            print("\r" + progress_line(live, opts, now), end="", flush=True)
        elif not tty and not opts.quiet and live.t0 is not None and \
                live.t >= live.printed_at + opts.progress_every - 1e-9:
            live.printed_at = live.t
            live.refresh()
            print(progress_line(live, opts, now), flush=True)
    if tty:
        print()
    ex.remove_node(node)
    live.refresh()
    return code, live


def progress_line(live: Live, opts, now: float) -> str:
    rtf = (live.t - (live.t0 or 0)) / max(1e-9, now - live.wall0) if live.t0 is not None else 0.0
    active = live.active if live.active is not None else list(live.status)
    ready = sum(1 for r, s in live.status.items() if s.ready and r in active)
    err = "   -   " if not math.isfinite(live.com_error) else f"{live.com_error * 100:6.2f} cm"
    n = len(active) if live.active is not None else opts.robots
    line = (f"t {live.t:6.1f}/{opts.duration:g} s  x{rtf:5.1f}  CoM error {err}  "
            f"viable {'yes' if live.viable else 'no '}  ready {ready}/{n} live  failed {len(live.failed)}")
    goals = getattr(opts, "goals", None)
    if goals and live.last_state is not None:
        com = live.last_state.com
        moving = sum(1 for r, s in live.status.items() if s.state_name in ("TRANSPORT", "ARRIVED") and r in active)
        line += f"  to goal {math.hypot(goals[-1][0] - com.x, goals[-1][1] - com.y):5.2f} m ({moving} transporting)"
    return line


def report(code: int, live: Live | None, bag, opts) -> int:
    """Print the run's summary (from the bag when there is one); -> the final exit code."""
    last = live.last_state if live else None
    if not bag and last is not None:
        from swarm_bags.bag import live_mask
        from swarm_core.run import brief
        from swarm_ros_util import from_time_msg
        shares = ", ".join(f"{r} {v:.3f}" for r, v, c in zip(last.robots, last.load_shares, last.contact) if c)
        err = "-" if math.isnan(last.com_error) else f"{last.com_error * 100:.2f} cm"
        failed = [r for r, f in zip(last.robots, last.failed) if f]
        idle = [r for r, x, c in zip(last.robots, live_mask(last), last.contact) if x and not c]
        live = "-" if math.isnan(last.live_com_error) else f"{last.live_com_error * 100:.2f} cm"
        print(f"summary (live, not recorded): t {from_time_msg(last.header.stamp):.1f} s, "
              f"final CoM error {err}, viable {last.viable} (robots carrying); paper's metric (every live robot) "
              f"{live}, viable {last.live_viable}; load shares {shares or '-'}"
              + (f"; failed {brief(failed)}" if failed else "")
              + (f"; NOT CARRYING {brief(idle)}" if idle else ""))
        if code == 0 and not last.viable:
            code = 1
    if bag and bag.exists():
        from swarm_bags.bag import BagError, format_summary, summary
        try:
            s = summary(bag)
        except BagError as exc:
            print(f"no summary: {exc}")
            return code or 3
        (bag.parent / f"{bag.stem}.summary.json").write_text(json.dumps(s, indent=2))
        print(format_summary(s))
        if opts.plot:
            from swarm_bags.bag import load_run
            from swarm_view.figures import plot_run
            png = bag.with_suffix(".png")
            name = opts.shape if not opts.payload else opts.payload
            plot_run(load_run(bag, keep_states=True), png, title=f"{name} / {opts.method} / {opts.robots} robots")
            print(f"  figure        {png}")
        if code == 0 and (not s["final_viable"] or s.get("goal_reached") is False):
            code = 1
    return code
