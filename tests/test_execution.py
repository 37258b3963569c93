"""swarm_studies.execution (Dask) and swarm_bringup.domains (the launcher's host lease), without DDS."""
import argparse
import subprocess
import sys

import pytest

from swarm_bringup import domains
from swarm_core.usage import UsageError
from swarm_studies import execution, experiments


def _opts(*argv):
    ap = argparse.ArgumentParser()
    execution.add_argument(ap)
    return ap.parse_args(list(argv))


def test_the_scheduler_option_and_its_errors():
    assert execution.scheduler_of(_opts()) == "local"
    assert execution.scheduler_of(_opts("--jobs", "3")) == "local:3"
    assert execution.scheduler_of(_opts("--scheduler", "tcp://10.0.0.5:8786")) == "tcp://10.0.0.5:8786"
    assert execution.local_workers("local:5") == 5 and execution.local_workers("tcp://h:1") is None
    for argv, words in ((("--scheduler", "local:0"), "at least one worker"),
                        (("--scheduler", "my-cluster"), "expected local, local:N"),
                        (("--jobs", "2", "--scheduler", "local"), "not both"), (("--jobs", "0"), "at least 1")):
        with pytest.raises(UsageError, match=words):
            execution.scheduler_of(_opts(*argv))


def _square_or_fail(x):
    if x == 3:
        raise RuntimeError("three is refused")
    return x * x


def test_results_come_back_in_the_items_order_and_a_caught_failure_is_one_message():
    got = []
    res, errors = execution.run(_square_or_fail, range(7), "local:2", "t", chunk=2, catch=(RuntimeError,),
                                quiet=True, on_result=lambda item, r: got.append((item, r)))
    assert res == [0, 1, 4, None, 16, 25, 36] and errors == ["three is refused"]
    assert sorted(got) == [(0, 0), (1, 1), (2, 4), (4, 16), (5, 25), (6, 36)]


def test_no_scheduler_at_the_address_is_one_line_and_exit_2(capsys):
    code = experiments.main(["--offline", "--methods", "potential", "--shapes", "circle", "--sizes", "3",
                             "--seeds", "1", "--duration", "1", "--scheduler", "tcp://127.0.0.1:9", "--out", "/tmp/x"])
    err = capsys.readouterr().err
    assert code == 2 and "no Dask scheduler answers there" in err and "Traceback" not in err


def test_the_offline_sweep_is_the_same_on_one_and_on_two_workers(tmp_path):
    """The deterministic columns of a cut-down offline sweep, local:1 against local:2 (rows arrive in another
    order; the files must not care)."""
    argv = ["--offline", "--methods", "potential", "oddrugs", "--shapes", "circle", "cross", "--sizes", "3",
            "--seeds", "2", "--duration", "12"]
    assert experiments.main([*argv, "--scheduler", "local:1", "--out", str(tmp_path / "one")]) == 0
    assert experiments.main([*argv, "--scheduler", "local:2", "--out", str(tmp_path / "two")]) == 0
    one = experiments.read_rows(tmp_path / "one" / "runs-offline.csv")
    two = experiments.read_rows(tmp_path / "two" / "runs-offline.csv")
    assert len(one) == 2 * 7 * 2 and [{k: r[k] for k in experiments.DETERMINISTIC} for r in one] == \
        [{k: r[k] for k in experiments.DETERMINISTIC} for r in two]
    assert (tmp_path / "one" / "summary-offline.md").read_text() == (tmp_path / "two" / "summary-offline.md").read_text()


HOLD = "import sys, time; from swarm_bringup import domains; l = domains.take(int(sys.argv[1])); print(l is not None, " \
       "flush=True); time.sleep(60)"


def test_a_domain_lease_is_exclusive_on_the_host_and_ends_with_its_holder(tmp_path, monkeypatch):
    monkeypatch.setenv("SWARM_DOMAIN_LEASES", str(tmp_path))
    holder = subprocess.Popen([sys.executable, "-c", HOLD, "42"], stdout=subprocess.PIPE, text=True,
                              env={**__import__("os").environ, "SWARM_DOMAIN_LEASES": str(tmp_path)})
    try:
        assert holder.stdout.readline().strip() == "True"
        assert domains.take(42) is None and domains.holder(42) == str(holder.pid)
        mine = domains.take(43)
        assert mine is not None
        mine.release()
    finally:
        holder.kill()                                 # kill -9: the kernel drops the flock with the process
        holder.wait()
    lease = domains.take(42)
    assert lease is not None
    lease.release()
    assert domains.candidates(100)[:3] == [100, 101, 1] and len(domains.candidates(0)) == 101
