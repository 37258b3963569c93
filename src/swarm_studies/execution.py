"""The one execution layer of every study: Dask distributed.

A study is many independent runs; each is one Dask task (pure runs: a few per task, see ``chunk``). ``--scheduler``
says where they run:

* ``local`` (the default): a ``LocalCluster`` with one single-threaded worker process per core of this machine;
  ``local:N``: N of them;
* ``tcp://HOST:8786``: a running cluster (``dask scheduler`` and ``dask worker tcp://HOST:8786`` processes started by
  hand, on this machine or others), whose workers have this project installed at the same path.

Results come back in the order of the items, whatever finished first, so a study's files do not depend on the
scheduler; a progress bar (tqdm) counts the tasks and the first line names Dask's dashboard. A graph run takes a free
ROS_DOMAIN_ID on its worker's host (the launcher's lease, ``swarm_bringup.domains``); discovery stays on that host.
Pure (no rclpy).
"""
from __future__ import annotations

import os
import re
import uuid
from contextlib import contextmanager

from swarm_core.usage import UsageError

DEFAULT = "local"
_LOCAL = re.compile(r"local(?::(\d+))?$")


def add_argument(ap) -> None:
    """``--scheduler`` (and ``--jobs N``, short for ``--scheduler local:N``) on a study's command line."""
    ap.add_argument("--scheduler", default=None, metavar="local[:N]|tcp://HOST:PORT",
                    help="where the runs go (Dask distributed): 'local' a LocalCluster of one worker process per core "
                         "(the default), 'local:N' N of them, 'tcp://HOST:8786' a running Dask cluster whose workers "
                         "have this project installed at the same path")
    ap.add_argument("--jobs", type=int, default=None, help="short for --scheduler local:JOBS")


def scheduler_of(o, ap=None) -> str:
    """The scheduler a study's options ask for, checked: a UsageError names what is wrong (with the tool's parser
    ``ap``: its one-line error and exit 2)."""
    if ap is not None:
        try:
            return scheduler_of(o)
        except UsageError as exc:
            ap.error(str(exc))
    if o.jobs is not None and o.scheduler is not None:
        raise UsageError("give --scheduler or --jobs, not both")
    if o.jobs is not None:
        if o.jobs < 1:
            raise UsageError(f"--jobs must be at least 1, got {o.jobs}")
        return f"local:{o.jobs}"
    spec = o.scheduler or DEFAULT
    check(spec)
    return spec


def check(spec: str) -> None:
    m = _LOCAL.match(spec)
    if m:
        if m.group(1) is not None and int(m.group(1)) < 1:
            raise UsageError(f"--scheduler {spec}: at least one worker")
        return
    if not re.match(r"(tcp|tls|inproc|ucx)://\S+$", spec):
        raise UsageError(f"--scheduler {spec!r}: expected local, local:N or a scheduler address such as "
                         "tcp://HOST:8786")


def local_workers(spec: str) -> int | None:
    """N of ``local:N`` (one per core for ``local``); None for a cluster address."""
    m = _LOCAL.match(spec)
    if not m:
        return None
    return int(m.group(1)) if m.group(1) else (os.cpu_count() or 1)


@contextmanager
def client(spec: str = DEFAULT, quiet: bool = False):
    """A Dask client on ``spec``'s cluster (a LocalCluster is started and stopped with it)."""
    from distributed import Client, LocalCluster
    check(spec)
    n = local_workers(spec)
    if n is not None:
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                               silence_logs=40)
        try:
            with Client(cluster) as c:
                _hello(c, f"local:{n}", quiet)
                yield c
        finally:
            cluster.close()
    else:
        try:
            c = Client(spec, timeout="10s")
        except OSError as exc:
            raise UsageError(f"--scheduler {spec}: no Dask scheduler answers there ({exc})") from None
        with c:
            if not c.scheduler_info().get("workers"):
                try:
                    c.wait_for_workers(1, timeout=60)
                except TimeoutError:
                    raise UsageError(f"--scheduler {spec}: the scheduler has no workers (none joined in 60 s; start "
                                     f"them with 'dask worker {spec}')") from None
            _hello(c, spec, quiet)
            yield c


def _hello(c, name: str, quiet: bool) -> None:
    if not quiet:
        workers = c.scheduler_info().get("workers", {})
        threads = sum(w.get("nthreads", 1) for w in workers.values())
        print(f"Dask: {name}, {len(workers)} worker(s), {threads} thread(s); dashboard {c.dashboard_link}",
              flush=True)


def run(fn, items, spec: str = DEFAULT, desc: str = "runs", label=str, chunk: int = 1, catch: tuple = (),
        done: int = 0, total: int | None = None, quiet: bool = False, on_result=None, unit: str = "run"
        ) -> tuple[list, list]:
    """``fn(item)`` for every item as Dask tasks on ``spec`` (``chunk`` items per task: for short pure runs);
    -> (results in the order of ``items``, error messages). An exception of a type in ``catch`` is one failed run
    (its message kept, the others go on); any other ends the study. ``on_result(item, result)`` is called on the
    client as each result arrives (e.g. to write a bag the worker sent back). The bar starts at ``done`` of
    ``total`` (``--resume``)."""
    from distributed import as_completed
    from tqdm import tqdm
    items = list(items)
    results: list = [None] * len(items)
    errors: list = []
    if not items:
        return results, errors
    chunks = [list(range(i, min(i + chunk, len(items)))) for i in range(0, len(items), max(1, chunk))]
    with client(spec, quiet) as c, tqdm(total=(total if total is not None else len(items) + done), initial=done,
                                        unit=unit, desc=desc, dynamic_ncols=True, disable=quiet) as bar:
        study = uuid.uuid4().hex[:8]                 # task keys unique on a cluster that several clients share
        futs = {c.submit(_batch, fn, [items[i] for i in idx], catch, key=f"{desc}-{study}-{idx[0]}", pure=False): idx
                for idx in chunks}
        for fut in as_completed(futs):
            idx = futs[fut]
            for i, (ok, value) in zip(idx, fut.result()):
                if ok:
                    results[i] = value
                    if on_result is not None:
                        on_result(items[i], value)
                else:
                    errors.append(value)
                    tqdm.write(f"error: {value}")
                bar.set_postfix_str(label(items[i]))
                bar.update(1)
    return results, errors


def _batch(fn, items, catch):
    """One task: ``fn`` on each item; a caught exception becomes (False, its message)."""
    out = []
    for it in items:
        try:
            out.append((True, fn(it)))
        except catch as exc:
            out.append((False, str(exc)))
    return out
