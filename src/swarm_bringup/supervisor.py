"""Starting and stopping the run's OS processes (the launcher's supervision; no rclpy).

Every child runs ``python -m MODULE ARGS --ros-args --params-file ...`` in a session of its own, with its output in
a log file. Like systemd's and ROS 2 launch's supervision, a child never outlives the launcher: it asks the kernel
for SIGTERM when its parent dies (Linux ``PR_SET_PDEATHSIG``, set between fork and exec), whatever kills the
launcher, ``kill -9`` included; the nodes finish cleanly on SIGTERM (the recorder finalizes its bag). The request
is made by a two-line stub that then ``exec``s the node (the setting survives exec), not in a ``preexec_fn``, which
is unsafe in a process with threads (the launcher runs DDS).
:meth:`Supervisor.stop` sends SIGINT, waits, and kills the process group of whatever is left.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

PR_SET_PDEATHSIG = 1
CONFIG_ERROR = 2          # a node's exit status for a bad parameter or payload (swarm_ros_util.fail)


# run in the child: ask for SIGTERM on the parent's death, stop if the parent is already gone, become the node
# (parent 0: started behind a prefix such as ssh, whose parent is not this launcher: no check)
_STUB = (f"import ctypes, os, sys; ctypes.CDLL(None).prctl({PR_SET_PDEATHSIG}, {int(signal.SIGTERM)}, 0, 0, 0); "
         "sys.argv[1] == '0' or os.getppid() == int(sys.argv[1]) or os._exit(1); "
         "os.execv(sys.executable, [sys.executable] + sys.argv[2:])")


def command(module: str, args, check_parent: bool = True) -> list:
    """The child's command line: the node under the parent-death stub (on Linux)."""
    if sys.platform != "linux":
        return [sys.executable, "-m", module, *args]
    return [sys.executable, "-c", _STUB, str(os.getpid()) if check_parent else "0", "-m", module, *args]


@dataclass
class Child:
    name: str
    proc: subprocess.Popen
    log: Path
    essential: bool = True
    expected_exit: bool = False

    def tail(self, n=8) -> str:
        try:
            return "\n".join(self.log.read_text(errors="replace").splitlines()[-n:])
        except OSError:
            return "(no log)"


class Supervisor:
    def __init__(self, logs: Path, env: dict, params_files: list):
        self.logs = logs
        self.env = env
        self.params_files = [str(p) for p in params_files]
        self.children: list[Child] = []

    def spawn(self, name: str, module: str, args=(), ros_args=(), essential=True, prefix=()) -> Child:
        """Start ``python -m module args --ros-args ros_args --params-file <each params file>``, behind ``prefix``
        (a command that runs the rest elsewhere and execs it, e.g. ``nsenter -t PID -n``: then the node is still this
        launcher's child and dies with it)."""
        self.logs.mkdir(parents=True, exist_ok=True)
        log = self.logs / f"{name}.log"
        ros = ["--ros-args", *ros_args]
        for p in self.params_files:
            ros += ["--params-file", p]
        with open(log, "w") as f:
            argv = [*prefix, *command(module, [*args, *ros], check_parent=not prefix)]
            proc = subprocess.Popen(argv, stdout=f, stderr=subprocess.STDOUT, env=self.env,
                                    start_new_session=True)
        c = Child(name, proc, log, essential)
        self.children.append(c)
        return c

    def stop(self, names=None, timeout=8.0):
        """SIGINT to the chosen running children, then SIGKILL to the process group of any still alive."""
        chosen = [c for c in self.children if (names is None or c.name in names) and c.proc.poll() is None]
        for c in chosen:
            c.expected_exit = True
            try:
                c.proc.send_signal(signal.SIGINT)
            except ProcessLookupError:
                pass
        end = time.monotonic() + timeout
        for c in chosen:
            try:
                c.proc.wait(max(0.1, end - time.monotonic()))
            except subprocess.TimeoutExpired:
                os.killpg(c.proc.pid, signal.SIGKILL)
                c.proc.wait()

    def config_errors(self) -> list[Child]:
        """Children that exited because of a bad parameter or payload (exit status 2)."""
        return [c for c in self.dead() if c.proc.returncode == CONFIG_ERROR]

    def error_line(self, c: Child) -> str:
        """The child's one-line error (its last line starting with 'error:'), or its last line."""
        lines = c.tail(20).splitlines()
        return next((ln for ln in reversed(lines) if ln.startswith("error:")), lines[-1] if lines else "(no output)")

    def dead(self) -> list[Child]:
        """Children that exited without being asked to."""
        return [c for c in self.children if c.proc.poll() is not None and not c.expected_exit]
