"""Lockstep bookkeeping (pure): which robots have answered tick k, who went silent, who is failed.

A robot answers tick k with one message stamped with tick k's time: its agent's ``actuation`` (kind "act"), or, for a
robot driven by a foreign controller (``external``), its ``cmd_vel`` (kind "cmd"). The simulator steps once every
live robot has answered. A robot silent for longer than the timeout (wall clock) is
marked failed: its robot stops and the run goes on without it.
"""
from __future__ import annotations

from dataclasses import dataclass, field

AGENT, EXTERNAL = "act", "cmd"     # the answer awaited of a robot: its agent's actuation, a foreign cmd_vel


@dataclass
class Barrier:
    names: list
    timeout: float = 5.0            # wall seconds a started agent may stay silent
    startup_timeout: float = 60.0   # wall seconds before the first answer of an agent
    tick: int = -1
    failed: dict = field(default_factory=dict)      # name -> reason
    started: set = field(default_factory=set)       # robots that have answered at least once
    _got: dict = field(default_factory=dict)        # name -> set of kinds for the current tick
    _since: float = 0.0
    _last: dict = field(default_factory=dict)       # name -> wall time of its last useful message
    absent: set = field(default_factory=set)        # robots not on the field yet: not waited for until they join
    external: set = field(default_factory=set)      # robots whose answer is a foreign cmd_vel, not an actuation

    def begin(self, tick: int, now: float) -> None:
        self.tick = tick
        self._got = {n: set() for n in self.names if n not in self.failed and n not in self.absent}
        self._since = now
        for n in self.names:
            self._last.setdefault(n, now)

    def answer(self, name: str, kind: str, tick: int, now: float) -> bool:
        """Record a message; True if it was the one awaited (right robot, right kind, right tick, the first)."""
        got = self._got.get(name)
        if got is None or tick != self.tick or got or kind != self.kind(name):
            return False
        got.add(kind)
        self._last[name] = now
        self.started.add(name)
        return True

    def kind(self, name: str) -> str:
        return EXTERNAL if name in self.external else AGENT

    def live(self) -> list:
        return [n for n in self.names if n not in self.failed and n not in self.absent]

    def waiting(self) -> list:
        """Live robots that have not yet answered the current tick."""
        return [n for n, got in self._got.items() if n not in self.failed and not got]

    def complete(self) -> bool:
        return not self.waiting()

    def expire(self, now: float) -> list:
        """Mark the robots that exceeded their timeout as failed; return the newly failed (name, reason)."""
        out = []
        for n in self.waiting():
            limit = self.timeout if n in self.started else self.startup_timeout
            silent = now - max(self._last.get(n, self._since), self._since)
            if silent > limit:
                reason = (f"no answer to tick {self.tick} for {silent:.1f} s" if n in self.started
                          else f"never answered within the {limit:.0f} s start-up timeout")
                out.append((n, reason))
        for n, reason in out:
            self.fail(n, reason)
        return out

    def join(self, name: str, now: float) -> None:
        """The robot is on the field from the next tick on: wait for it (its silence counts from now)."""
        self.absent.discard(name)
        self._last[name] = now

    def fail(self, name: str, reason: str) -> None:
        self.failed.setdefault(name, reason)
        self._got.pop(name, None)


@dataclass
class RecorderGate:
    """Keeps a lockstep simulator within ``window`` ticks of what a recorder has written (pure).

    A reliable KEEP_LAST writer drops a sample a slow reader has not acknowledged once ``depth`` newer ones exist, and
    a reader's own KEEP_LAST queue drops what its node has not yet taken: a recorder that falls behind (a loaded
    machine, a paused process) loses ticks, silently. The recorder reports the last tick it wrote
    (``/swarm/recorded``); the simulator does not start tick k while that is older than k - ``window``. The gate is
    open (waits for nothing) until a report has come (``engage``), and opens for good when the recorder has reported
    nothing for ``timeout`` wall seconds while the simulator waits, or has left (``give_up``): a dead recorder must not
    stop the run."""
    window: int = 100               # ticks the simulator may run ahead of the recorder
    timeout: float = 30.0           # wall seconds without a report, while blocked, before the gate opens for good
    recorded: int = -1              # last tick the recorder reported written
    engaged: bool = False
    given_up: str = ""              # why the gate opened for good ('' while it holds)
    _since: float | None = None     # wall time the current wait started, or of the last report during it

    def engage(self) -> None:
        if self.window > 0 and not self.given_up:
            self.engaged = True

    def report(self, tick: int, now: float) -> None:
        if tick > self.recorded:
            self.recorded = tick
            self._since = now if self._since is not None else None
        self.engage()

    def blocks(self, tick: int, now: float, window: int | None = None) -> bool:
        """True while tick ``tick`` must wait for the recorder (starts a wait's clock on the first call);
        ``window`` 0: until the recorder has written ``tick`` itself (the run's last)."""
        if not self.engaged or tick - self.recorded <= (self.window if window is None else window):
            self._since = None
            return False
        if self._since is None:
            self._since = now
        return True

    def expired(self, now: float) -> bool:
        """True (and the gate opens for good) when a wait has seen no report for ``timeout`` seconds."""
        if self._since is None or now - self._since < self.timeout:
            return False
        self.give_up(f"the recorder reported nothing for {now - self._since:.0f} s (it wrote up to tick "
                     f"{self.recorded})")
        return True

    def give_up(self, why: str) -> None:
        self.engaged, self.given_up, self._since = False, why, None
