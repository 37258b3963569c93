"""A study's graph runs on Dask over DDS: the same rows on a LocalCluster and on a cluster started by hand as a user
would (``dask scheduler`` + two ``dask worker`` processes), and a bag shipped back by a worker that cannot see the
study's folder."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from helpers import wait_until
from swarm_bags.bag import summary
from swarm_studies import experiments, sweep

DASK = str(Path(sys.executable).with_name("dask"))
# (the paper's planner-only study, which a graph sweep writes by default, is the same whatever the scheduler)
STUDY = ["--methods", "potential-refine", "oddrugs", "--shapes", "circle", "--sizes", "3", "--seeds", "1",
         "--duration", "5", "--no-planner-study"]


@pytest.fixture
def hand_started_cluster(tmp_path):
    """``dask scheduler`` on localhost and two single-threaded ``dask worker`` processes; its address."""
    info = tmp_path / "scheduler.json"
    procs = [subprocess.Popen([DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--dashboard-address", ":0",
                               "--scheduler-file", str(info)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        assert wait_until(info.exists, timeout=60.0)
        address = json.loads(info.read_text())["address"]
        procs += [subprocess.Popen([DASK, "worker", address, "--nworkers", "1", "--nthreads", "1"],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for _ in range(2)]
        from distributed import Client
        with Client(address, timeout="30s") as c:
            c.wait_for_workers(2, timeout=90)
        yield address
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(20)
            except subprocess.TimeoutExpired:
                p.kill()


@pytest.mark.slow
@pytest.mark.timeout(600)
def test_a_graph_sweep_on_a_hand_started_cluster_equals_the_local_one(tmp_path, hand_started_cluster):
    for name, scheduler in (("local", "local:1"), ("cluster", hand_started_cluster)):
        assert experiments.main([*STUDY, "--scheduler", scheduler, "--out", str(tmp_path / name),
                                 "--bags", str(tmp_path / f"bags-{name}")]) == 0
    local = experiments.read_rows(tmp_path / "local" / "runs.csv")
    cluster = experiments.read_rows(tmp_path / "cluster" / "runs.csv")
    assert [r["method"] for r in local] == ["potential-refine", "oddrugs"]
    assert (tmp_path / "local" / "summary.md").exists() and not (tmp_path / "local" / "planner-study.md").exists()
    assert [{k: r[k] for k in experiments.DETERMINISTIC} for r in local] == \
        [{k: r[k] for k in experiments.DETERMINISTIC} for r in cluster]
    assert all(Path(r["bag"]).parent == tmp_path / "bags-cluster" and Path(r["bag"]).exists() for r in cluster)
    # --resume on the cluster: the complete bags are reused, nothing runs again, the same rows
    stamps = {r["bag"]: Path(r["bag"]).stat().st_mtime_ns for r in cluster}
    assert experiments.main([*STUDY, "--scheduler", hand_started_cluster, "--resume", "--out", str(tmp_path / "again"),
                             "--bags", str(tmp_path / "bags-cluster")]) == 0
    again = experiments.read_rows(tmp_path / "again" / "runs.csv")
    assert again == cluster and {b: Path(b).stat().st_mtime_ns for b in stamps} == stamps


@pytest.mark.slow
def test_a_worker_without_the_study_folder_sends_the_bag_back(tmp_path):
    """The probe file absent (a worker on another host without the share): the run is recorded in the worker's
    temporary folder and its bag comes back with the row, byte for byte what the client then writes."""
    case = experiments.Case("oddrugs", experiments.NO_DISPERSION, "cluster", "circle", 3, 0)
    bags, logs = tmp_path / "bags", tmp_path / "logs"
    bags.mkdir()
    logs.mkdir()
    job = experiments.graph_run(case, bags, 5.0, logs, str(tmp_path / "no-such-probe"))
    res = sweep.graph_task(job)
    assert not Path(job.bag).exists() and res.bag[:8] == b"\x89MCAP0\r\n" and b"real-time factor" in res.log
    assert res.row["bag"] == job.bag
    Path(job.bag).write_bytes(res.bag)
    s = summary(job.bag)
    assert s["complete"] and res.row["final_com_error_m"] == s["final_com_error_m"]
