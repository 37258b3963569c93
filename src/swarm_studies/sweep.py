"""The sweep runner of every study (``swarm-experiments``, its ``--resilience`` study): one run through the real
launcher on a ROS domain of its own, ``--resume``'s test of a finished bag, and the pool that runs the pending cases
side by side with a progress bar."""
from __future__ import annotations

import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

from swarm_bags.bag import BagError, summary


def launch_run(args: list, bag: Path, domain: int, duration: float, log_dir: Path) -> None:
    """One run through the real launcher on its own ROS domain, recorded to ``bag``; its output in the log folder.
    A launcher that fails (exit status other than 0 or 1: viable or not) raises RuntimeError."""
    cmd = [sys.executable, "-m", "swarm_bringup.launch", *args, "--duration", str(duration), "--record", str(bag),
           "--quiet", "--domain-id", str(domain)]
    log = log_dir / f"{bag.stem}.log"
    with open(log, "w") as f:
        proc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, env=dict(os.environ, ROS_DOMAIN_ID=str(domain)),
                              timeout=duration * 20 + 300)
    if proc.returncode not in (0, 1):
        raise RuntimeError(f"{bag.stem}: the launcher exited with {proc.returncode} (see {log})")


def reusable(bag: Path) -> bool:
    """``--resume``: the bag exists and holds a complete run."""
    try:
        return bag.exists() and summary(bag)["complete"]
    except (BagError, OSError, ValueError):
        return False                                   # unreadable or unfinished: run it again


def run_cases(pending, run_one, jobs: int, done: int, total: int, desc: str, domain_base: int, label=str) -> tuple:
    """``run_one(case, domain)`` for every pending case, ``jobs`` side by side, each on a ROS domain of its own;
    a progress bar over ``total`` cases of which ``done`` are already in. -> (rows, error messages)."""
    from tqdm import tqdm
    rows, errors = [], []
    with tqdm(total=total, initial=done, unit="run", desc=desc, dynamic_ncols=True) as bar, \
            ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futs = {pool.submit(run_one, c, (domain_base + 7 * k) % 100 + 1): c for k, c in enumerate(pending)}
        for fut in as_completed(futs):
            try:
                rows.append(fut.result())
            except (RuntimeError, BagError, subprocess.TimeoutExpired) as exc:
                errors.append(str(exc))
                tqdm.write(f"error: {exc}")
            bar.set_postfix_str(label(futs[fut]))
            bar.update(1)
    return rows, errors
