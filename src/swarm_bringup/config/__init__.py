"""The installed parameter files (``agent.yaml``, ``sim.yaml``, ``noisy.yaml``): package data, found by name."""
from __future__ import annotations

from importlib import resources
from pathlib import Path


class ConfigFileError(ValueError):
    pass


def installed() -> dict:
    """{name: path} of the parameter files shipped with the package."""
    root = resources.files(__name__)
    return {Path(str(p)).stem: Path(str(p)) for p in root.iterdir() if str(p).endswith(".yaml")}


def resolve_params(name_or_path: str) -> Path:
    """A parameter file given as a path, or as the name of an installed one (``noisy`` or ``noisy.yaml``)."""
    p = Path(name_or_path)
    if p.is_file():
        return p
    files = installed()
    if p.stem in files and p.parent == Path(".") and p.suffix in ("", ".yaml"):
        return files[p.stem]
    raise ConfigFileError(f"--params: no such file {name_or_path} (installed parameter files: "
                          f"{', '.join(sorted(files))})")
