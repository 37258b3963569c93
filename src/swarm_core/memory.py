"""The memory of a long tick loop (pure: no rclpy): the garbage collector and the C heap.

The collector. Big swarms allocate about 10^5 short-lived objects a tick (a reading and a peer record per robot
heard), and CPython's default thresholds (700, 10, 10) then run hundreds of young collections a tick and a full one
every tick or two over a heap of millions of objects: measured on the pure loop at 500 robots, 4.4 ticks/s against
6.7 with the collector off. :func:`settle` is called once the start-up is done: what exists then is frozen out of
every collection (``gc.freeze``), and collections are rarer. Reference cycles are still collected (the collector
stays on), only later.

The heap (:func:`steady_heap`). A tick's numpy temporaries of more than 128 kB (the simulator's range-and-bearing
encoder at 100 robots: several arrays of 3 MB; the sensors' n x n arrays past ~130 robots) are, by glibc's default,
mapped fresh from the kernel and unmapped again every tick, and every page of them faults on first touch: measured
in the simulator node at 100 robots, the readings' encoding took 3.0 ms a tick against 1.1 ms with the heap kept.
glibc is told to keep such blocks in its heap and not to give the heap's top back: the process keeps its peak
tick's memory (measured mid-run at 200 robots: the simulator 179 MB against 162 MB, the agent processes unchanged),
the tick stops paying for pages. Elsewhere than glibc nothing changes.
"""
from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import gc

THRESHOLDS = (50_000, 20, 100)       # young objects between collections; young / middle collections per next one
M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3     # glibc's mallopt parameters (malloc.h)
MMAP_THRESHOLD = 32 * 1024 * 1024   # blocks below this come from the heap (glibc's largest allowed value) [bytes]
TRIM_THRESHOLD = 256 * 1024 * 1024  # free memory at the heap's top kept for the next tick [bytes]
_steady = None


def steady_heap() -> bool:
    """Keep a tick's large temporaries in the C heap (once per process; glibc only): True if glibc took it."""
    global _steady
    if _steady is None:
        try:
            libc = ctypes.CDLL(ctypes.util.find_library("c") or None)
            _steady = bool(libc.mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and \
                bool(libc.mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD))
        except (OSError, AttributeError):      # not glibc (musl, macOS): its own allocator, left as it is
            _steady = False
    return _steady


def settle() -> None:
    """After start-up: collect once, freeze the survivors, and collect less often from then on."""
    gc.collect()
    gc.freeze()
    gc.set_threshold(*THRESHOLDS)
    steady_heap()


@contextlib.contextmanager
def fewer_collections():
    """The thresholds of :func:`settle` for one loop (the offline closed loop: many runs share a process, so
    nothing is frozen), the caller's restored after; and :func:`steady_heap` (for the rest of the process)."""
    steady_heap()
    old = gc.get_threshold()
    gc.set_threshold(*THRESHOLDS)
    try:
        yield
    finally:
        gc.set_threshold(*old)
