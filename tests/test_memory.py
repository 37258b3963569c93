"""The tick loop's garbage collector (swarm_core.memory): fewer collections while a loop runs, the caller's
thresholds back after it; the nodes freeze what start-up built."""
import gc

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
