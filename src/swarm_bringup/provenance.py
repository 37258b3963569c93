"""What a run is: its description stored in the bag (command line, version, options, domain) and the checks of its
arguments that need more than argparse (pure: no rclpy; the launcher's look at the graph is :mod:`.graph`)."""
from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path


def version() -> str:
    """``git describe`` of the source tree when it is a checkout, else the installed package's version."""
    src = Path(__file__).resolve().parents[2]
    try:
        out = subprocess.run(["git", "-C", str(src), "describe", "--always", "--dirty", "--tags"],
                             capture_output=True, text=True, timeout=5)
        if out.returncode == 0 and out.stdout.strip():
            return out.stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        pass
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as pkg_version
    try:
        return pkg_version("swarm-transport")
    except PackageNotFoundError:
        return "unknown"


def run_metadata(opts, domain: int) -> str:
    """The run's description, as stored in the bag's metadata (JSON)."""
    d = {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(opts).items()}
    d.update(command=" ".join([Path(sys.argv[0]).name, *sys.argv[1:]]), version=version(), domain_id=domain,
             started=time.strftime("%Y-%m-%dT%H:%M:%S%z"))
    return json.dumps(d, default=str)
