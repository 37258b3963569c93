"""ROS_DOMAIN_ID leases on this host: a launcher holds its run's domain for its whole life, so that two launchers
started at the same moment (two study workers, two terminals) never pick the same one.

Discovery alone cannot tell: two launchers that look at a free domain in the same second both find it empty. A lease
is an exclusive ``flock`` on ``<tmp>/swarm-ros-domains/<id>.lock``, taken without blocking and released by the
kernel when the holder exits, however it exits (kill -9 included), so no stale lease survives its launcher. The
file holds the holder's pid, for the refusal's message. A lease is per host: DDS discovery on another host is the
launcher's graph check (``graph.graph_on_domain``), as before. Pure (no rclpy).
"""
from __future__ import annotations

import fcntl
import os
import tempfile
from pathlib import Path

LOWEST, HIGHEST = 1, 101        # Fast DDS's usable ids on Linux are 0-101; 0 is everyone's default, so not picked


def lease_dir() -> Path:
    d = Path(os.environ.get("SWARM_DOMAIN_LEASES", Path(tempfile.gettempdir()) / "swarm-ros-domains"))
    d.mkdir(parents=True, exist_ok=True)
    try:
        d.chmod(0o1777)            # one folder for every user of the host (DDS domains are the host's)
    except OSError:
        pass                       # made by another user: theirs to set
    return d


class Lease:
    """An exclusive hold on one domain id on this host; ``release()`` (or the process's end) gives it back."""

    def __init__(self, domain: int, fd: int):
        self.domain, self._fd = domain, fd

    def release(self) -> None:
        if self._fd is not None:
            os.close(self._fd)          # closing the descriptor drops the flock
            self._fd = None


def holder(domain: int) -> str:
    """The pid written by the lease's holder (or '?')."""
    try:
        return (lease_dir() / f"{domain}.lock").read_text().strip() or "?"
    except OSError:
        return "?"


def take(domain: int) -> Lease | None:
    """The lease of ``domain``, or None when another process on this host holds it."""
    path = lease_dir() / f"{domain}.lock"
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
    except OSError:
        return None                                    # another user's file we cannot open: theirs
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        return None
    os.ftruncate(fd, 0)
    os.write(fd, f"{os.getpid()}\n".encode())
    return Lease(domain, fd)


def candidates(start: int) -> list[int]:
    """Every pickable id, from ``start`` (e.g. from the pid, so that launchers spread) round the range."""
    span = HIGHEST - LOWEST + 1
    return [LOWEST + (start - LOWEST + i) % span for i in range(span)]
