"""The garbage collector of a long tick loop (pure: no rclpy). Big swarms allocate about 10^5 short-lived objects
a tick (a reading and a peer record per robot heard), and CPython's default thresholds (700, 10, 10) then run
hundreds of young collections a tick and a full one every tick or two over a heap of millions of objects: measured
on the pure loop at 500 robots, 4.4 ticks/s against 6.7 with the collector off. :func:`settle` is called once the
start-up is done: what exists then is frozen out of every collection (``gc.freeze``), and collections are rarer.
Reference cycles are still collected (the collector stays on), only later."""
from __future__ import annotations

import contextlib
import gc

THRESHOLDS = (50_000, 20, 100)       # young objects between collections; young / middle collections per next one


def settle() -> None:
    """After start-up: collect once, freeze the survivors, and collect less often from then on."""
    gc.collect()
    gc.freeze()
    gc.set_threshold(*THRESHOLDS)


@contextlib.contextmanager
def fewer_collections():
    """The thresholds of :func:`settle` for one loop (the offline closed loop: many runs share a process, so
    nothing is frozen), the caller's restored after."""
    old = gc.get_threshold()
    gc.set_threshold(*THRESHOLDS)
    try:
        yield
    finally:
        gc.set_threshold(*old)
