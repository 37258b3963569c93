"""The one-line refusals of every command-line tool (pure): a bad argument is a :class:`UsageError` (exit 2) that
names the option, before anything starts."""
from __future__ import annotations

import os
from pathlib import Path


class UsageError(ValueError):
    """A bad argument or a refusal: one line, exit 2."""


def check_writable(path, option: str) -> None:
    """``path`` (and its folder) can be made and written to: a one-line :class:`UsageError` naming ``option``
    before anything starts, not a traceback at the end."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        existed = path.exists()
        with open(path, "ab"):
            pass
        if not existed:
            os.unlink(path)
    except OSError as exc:
        raise UsageError(f"{option} {path}: cannot write there ({exc.strerror})") from None


def read_yaml(path, error=UsageError, prefix: str = ""):
    """A user's YAML (or JSON) file's data; a file that cannot be read or parsed raises ``error`` with one line,
    ``prefix`` first (e.g. the option that named the file)."""
    import yaml
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except OSError as exc:
        raise error(f"{prefix}{path}: cannot read it ({exc.strerror})") from None
    except yaml.YAMLError as exc:
        raise error(f"{prefix}{path}: not YAML or JSON ({str(exc).splitlines()[0]})") from None
