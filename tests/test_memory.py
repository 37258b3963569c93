"""The tick loop's garbage collector (swarm_core.memory): fewer collections while a loop runs, the caller's
thresholds back after it; the nodes freeze what start-up built; a tick's large temporaries stay in the C heap."""
import gc
import subprocess
import sys

import pytest

from swarm_core import memory


def test_a_loop_collects_less_often_and_gives_the_thresholds_back():
    before = gc.get_threshold()
    with memory.fewer_collections():
        assert gc.get_threshold() == memory.THRESHOLDS != before
    assert gc.get_threshold() == before


def test_settle_freezes_what_start_up_built():
    before = gc.get_threshold()
    keep = [[i] for i in range(1000)]                # start-up's objects
    try:
        memory.settle()
        assert gc.get_freeze_count() >= len(keep) and gc.get_threshold() == memory.THRESHOLDS
    finally:
        gc.unfreeze()
        gc.set_threshold(*before)


FAULTS = """
import resource, sys
import numpy as np
from swarm_core import memory
from swarm_core.sensors import range_and_bearing as rab
if sys.argv[1] == "steady":
    assert memory.steady_heap()
n = 100
rng = np.random.default_rng(0)
poses = np.column_stack([rng.uniform(-3, 3, (n, 2)), rng.uniform(-3, 3, n)])
names = [f"fb{i}" for i in range(n)]
def tick(k):                  # the simulator's readings of a tick, encoded (a new broadcast table each tick)
    rows = rab.rows(names, poses, [True] * n, [bytes([83, k % 7, 1, 3])] * n, (0.0, 0.0), rng, 10.0)
    rab.encode_many((1, 2), names, rows)
for k in range(3):
    tick(k)
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for k in range(20):
    tick(k)
print(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
"""


@pytest.mark.skipif(not memory.steady_heap(), reason="not glibc: its allocator is left as it is")
def test_a_ticks_large_temporaries_stop_faulting_pages_once_the_heap_is_kept():
    """The simulator's readings of 100 robots, encoded: glibc maps the encoder's blocks of several MB fresh and
    gives them back, so every tick's pages fault again (about 1500 a tick here; 3.0 against 1.1 ms a tick for the
    encoding in the simulator node). With the heap kept, 20 ticks fault almost no page."""
    faults = {how: int(subprocess.run([sys.executable, "-c", FAULTS, how], capture_output=True, text=True,
                                      check=True).stdout) for how in ("default", "steady")}
    assert faults["default"] > 20 * 500 and faults["steady"] < 500, faults
