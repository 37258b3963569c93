"""The public OddRuGS reference code's benchmark payloads (its units: radius 4), for benchmarks and tests."""
from __future__ import annotations

import numpy as np


def circle(k: int = 128, radius: float = 4.0) -> np.ndarray:
    """k vertices on a circle, coordinates rounded to 3 decimals as in the reference code."""
    a = np.arange(k) * 2 * np.pi / k
    return np.round(radius * np.c_[np.cos(a), np.sin(a)], 3)


def box(per_side: int = 32, side: float = 8.0) -> np.ndarray:
    """Boundary points of a square, ``per_side`` per side including the shared corners (124 for 32)."""
    h = side / 2
    t = np.arange(per_side - 1) * side / (per_side - 1) - h
    one = np.ones(per_side - 1)
    return np.r_[np.c_[t, -h * one], np.c_[h * one, t], np.c_[-t, h * one], np.c_[-h * one, -t]]


def points(name: str) -> np.ndarray:
    if name == "circle":
        return circle()
    if name in ("box", "square"):
        return box()
    raise ValueError(f"unknown reference payload {name!r}; choose circle or box")
