"""A study's graph runs (``swarm-experiments``, its ``--resilience`` study): one run through the real launcher as a
Dask task (swarm_studies.execution), its bag and summary row back to the study, and ``--resume``'s test of a
finished bag.

Where the worker sees the study's bag folder (the same machine, or a shared filesystem), the launcher records
straight into it; where it does not (a worker on another host without the share), the run is recorded in the
worker's temporary folder and its bag and log travel back with the row, and the client writes them where the study
keeps its bags. Which of the two is decided per task by a probe file the client leaves in the bag folder.
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import uuid
from contextlib import contextmanager
from pathlib import Path
from typing import NamedTuple

from swarm_bags.bag import BagError, summary

FAILED = (RuntimeError, BagError, subprocess.TimeoutExpired)     # one run failed; the study goes on


def launch_run(args: list, bag: Path, duration: float, log_dir: Path) -> None:
    """One run through the real launcher, recorded to ``bag``; its output in the log folder. The launcher takes a
    free ROS_DOMAIN_ID on this host (its lease). A launcher that fails (exit status other than 0 or 1: viable or
    not) raises RuntimeError with the end of its log."""
    cmd = [sys.executable, "-m", "swarm_bringup.launch", *args, "--duration", str(duration), "--record", str(bag),
           "--quiet"]
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    log = log_dir / f"{bag.stem}.log"
    with open(log, "w") as f:
        proc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, env=env, timeout=duration * 20 + 300)
    if proc.returncode not in (0, 1):
        tail = " | ".join(log.read_text(errors="replace").strip().splitlines()[-3:])
        raise RuntimeError(f"{bag.stem}: the launcher exited with {proc.returncode} ({log}: {tail})")


def reusable(bag: Path) -> bool:
    """``--resume``: the bag exists and holds a complete run."""
    try:
        return bag.exists() and summary(bag)["complete"]
    except (BagError, OSError, ValueError):
        return False                                   # unreadable or unfinished: run it again


class Shipped(NamedTuple):
    """A graph task's result: the study's row, and the bag's and log's bytes when the worker could not write them
    into the study's folders (None when it did)."""
    row: dict
    bag: bytes | None = None
    log: bytes | None = None


class GraphRun(NamedTuple):
    """What a worker needs for one graph run: launcher arguments, where the study keeps the bag and log, the probe
    that tells whether those folders are visible here, ``row(bag) -> dict`` (a picklable callable), and the files
    the arguments name (path, text), which a worker without the study's folders writes again for itself."""
    args: list
    bag: str
    logs: str
    probe: str
    duration: float
    row: object
    files: tuple = ()


def graph_task(job: GraphRun) -> Shipped:
    """One Dask task: the run, its row from its bag; the bag shipped back when the study's folder is not here."""
    bag, logs = Path(job.bag), Path(job.logs)
    if Path(job.probe).exists():
        launch_run(job.args, bag, job.duration, logs)
        return Shipped(job.row(bag))
    with tempfile.TemporaryDirectory(prefix="swarm-study-") as tmp:
        local, args = Path(tmp) / bag.name, list(job.args)
        for path, text in job.files:
            mine = Path(tmp) / Path(path).name
            mine.write_text(text)
            args = [str(mine) if a == path else a for a in args]
        launch_run(args, local, job.duration, Path(tmp))
        row = job.row(local)
        row["bag"] = str(bag)
        return Shipped(row, local.read_bytes(), (Path(tmp) / f"{bag.stem}.log").read_bytes())


@contextmanager
def probe(bags: Path):
    """The probe file in the bag folder while the study runs."""
    p = bags / f".study-{uuid.uuid4().hex}"
    p.write_text("workers that see this file write the study's bags here\n")
    try:
        yield str(p)
    finally:
        p.unlink(missing_ok=True)


def run_graph(jobs: list, scheduler: str, desc: str, done: int, total: int, label=str) -> tuple[list, list]:
    """Every GraphRun as a Dask task -> (rows in the order of ``jobs``, error messages); bags and logs that came
    back are written where the study keeps them."""
    from . import execution

    def arrived(job, res: Shipped):
        if res.bag is not None:
            Path(job.bag).write_bytes(res.bag)
            (Path(job.logs) / f"{Path(job.bag).stem}.log").write_bytes(res.log or b"")
    results, errors = execution.run(graph_task, jobs, scheduler, desc, label=label, catch=FAILED, done=done,
                                    total=total, on_result=arrived)
    return [r.row for r in results if r is not None], errors
