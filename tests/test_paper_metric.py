"""The paper's metric (every live robot, touching the payload or not) beside the carriers': the world's, the time
series' and the bag's, and the pure closed loop that the acceptance table comes from against the graph."""
import math
import subprocess
import sys

import numpy as np
import pytest

from helpers import env_for, fresh_domain
from swarm_core import timeline
from swarm_core.payload import make_payload, preset
from swarm_sim.world import World

SQUARE = [[-0.4, -0.4], [0.4, -0.4], [0.4, 0.4], [-0.4, 0.4]]


def test_a_robot_mid_step_counts_for_the_paper_not_for_the_carriers():
    """Three robots round a square, one 3 cm off (stepping): two carriers have no hull (not viable); the paper's
    polygon of all three holds the CoM."""
    r = 0.086
    w = World(make_payload(SQUARE), ["a", "b", "c"],
              [[-0.4 - r, -0.2, 0], [0.4 + r, -0.2, 0], [0, 0.4 + r + 0.03, 0]])
    g = w.state()
    assert list(g.contact) == [True, True, False] and not g.viable
    assert g.live_viable and g.live_com_error == pytest.approx(math.hypot(0, (0.4 + r + 0.03 - 0.4) / 3), abs=1e-6)


def test_the_series_metrics_by_hand():
    t = np.arange(0, 40.1, 1.0)
    err = np.where(t < 5, np.nan, np.where(t < 20, 0.05, 0.008))
    err[30] = 0.02                                     # one excursion above 1 cm at 30 s
    viable = np.isfinite(err)
    m = timeline.both(t, err, viable, np.full_like(t, 0.004), np.ones_like(t, bool), disperse_t=3.0)
    assert (m["time_to_viable_s"], m["viable_after_dispersion_s"], m["com_error_30s_m"]) == (5.0, 2.0, 0.02)
    assert (m["time_to_1cm_s"], m["settled_1cm_s"], m["final_com_error_m"]) == (20.0, 31.0, 0.008)
    assert (m["live_time_to_viable_s"], m["live_com_error_30s_m"], m["live_settled_1cm_s"]) == (0.0, 0.004, 0.0)
    assert m["final_live_com_error_m"] == 0.004 and m["final_live_viable"]
    assert timeline.metrics(t[:20], err[:20], viable[:20])["com_error_30s_m"] is None       # a shorter run


@pytest.mark.slow
def test_the_pure_loop_gives_the_graphs_run_and_both_metrics(tmp_path, ros_context):
    """The acceptance table comes from the pure closed loop: the same case on the real graph (lockstep, recorded)
    gives the same CoM errors tick by tick, with either metric, and the same summary figures."""
    from swarm_bags.bag import load_run, summary
    from swarm_studies import offline
    bag = tmp_path / "run.mcap"
    domain = fresh_domain()
    r = subprocess.run([sys.executable, "-m", "swarm_bringup.launch", "--domain-id", domain, "--shape", "square",
                        "-n", "5", "--placement", "around", "--dispersion", "step", "--seed", "3", "--duration", "20",
                        "--record", str(bag), "--quiet"], env=env_for(domain), capture_output=True, text=True,
                       timeout=300)
    assert r.returncode in (0, 1), r.stdout + r.stderr
    d = load_run(bag)
    run = offline.run(preset("square"), 5, 20.0, placement="around", seed=3, params={"dispersion": "step"})
    k = len(run.t)
    assert k == 200 and len(d.t) > k and np.allclose(d.t[:k], run.t), r.stdout
    for graph, pure in ((d.com_error, run.com_error), (d.live_com_error, run.live_com_error)):
        assert np.allclose(graph[:k], pure, atol=1e-6, equal_nan=True)
    assert np.array_equal(d.live_viable[:k], run.live_viable) and np.array_equal(d.viable[:k], run.viable)
    s, o = summary(bag), offline.summary(run)
    for key in ("time_to_viable_s", "live_time_to_viable_s", "viable_after_dispersion_s", "dispersion_start_s"):
        assert s[key] == pytest.approx(o[key], abs=0.11), key      # the bag holds one tick more (the last state)
