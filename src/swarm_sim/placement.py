"""Initial robot poses around a payload: ``cluster`` (the hard case), ``ring`` (random, 0.3-0.8 m out), ``near``
(the paper's set-up, its Fig. 2: random, a short distance outside the payload all round it), or explicit."""
from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import Point

from swarm_core import footbot
from swarm_core.payload import Payload

PLACEMENTS = ("cluster", "ring", "near")
NEAR_GAP = (0.2, 0.5)        # [m] rim-to-payload distances of the ``near`` placement (the paper's Fig. 2, judged)


class PlacementError(ValueError):
    """Initial poses that cannot be used; the message names the problem."""


def cluster(payload: Payload, n: int, rng: np.random.Generator, gap: float = 0.25, per_row: int = 5) -> np.ndarray:
    """All robots side by side on the payload's -x side, ``gap`` m from it, rows of ``per_row`` facing random ways."""
    x0, y0, x1, y1 = payload.polygon.bounds
    pitch = 2 * footbot.RADIUS + 0.04
    cy = 0.5 * (y0 + y1)
    poses = []
    for k in range(n):
        row, col = divmod(k, per_row)
        in_row = min(per_row, n - row * per_row)
        x = x0 - gap - footbot.RADIUS - row * pitch
        y = cy + (col - 0.5 * (in_row - 1)) * pitch
        poses.append((x, y, rng.uniform(-math.pi, math.pi)))
    return np.array(poses)


def ring(payload: Payload, n: int, rng: np.random.Generator, near: float = 0.3, far: float = 0.8,
         max_tries: int = 100000) -> np.ndarray:
    """Random poses whose rims are ``near``-``far`` m from the payload, not overlapping each other."""
    band = payload.polygon.buffer(far + footbot.RADIUS)
    bx0, by0, bx1, by1 = band.bounds
    out: list[tuple[float, float, float]] = []
    for _ in range(max_tries):
        if len(out) == n:
            break
        x, y = rng.uniform(bx0, bx1), rng.uniform(by0, by1)
        rim = payload.polygon.distance(Point(x, y)) - footbot.RADIUS
        if not near <= rim <= far:
            continue
        if any(math.hypot(x - a, y - b) < 2 * footbot.RADIUS + 0.02 for a, b, _ in out):
            continue
        out.append((x, y, rng.uniform(-math.pi, math.pi)))
    if len(out) < n:
        raise PlacementError(f"could not place {n} robots {near}-{far} m around the payload; "
                             "use fewer robots, a wider band or the cluster placement")
    return np.array(out)


def explicit(poses) -> np.ndarray:
    p = np.asarray(poses, dtype=float)
    if p.ndim != 2 or p.shape[1] not in (2, 3) or not np.all(np.isfinite(p)):
        raise PlacementError("explicit poses must be finite [x, y] or [x, y, yaw] rows")
    if p.shape[1] == 2:
        p = np.c_[p, np.zeros(len(p))]
    return p


def initial_poses(payload: Payload, n: int, placement, seed: int, near_gap=NEAR_GAP) -> np.ndarray:
    """``near_gap``: (min, max) rim-to-payload distance [m] of the ``near`` placement."""
    rng = np.random.default_rng([seed, 7])
    if isinstance(placement, str):
        if placement == "cluster":
            poses = cluster(payload, n, rng)
        elif placement == "ring":
            poses = ring(payload, n, rng)
        elif placement == "near":
            lo, hi = (float(x) for x in near_gap)
            if not 0 <= lo <= hi:
                raise PlacementError(f"the near placement's gap must be 0 <= min <= max, got {lo}, {hi}")
            poses = ring(payload, n, rng, near=lo, far=hi)
        else:
            raise PlacementError(f"unknown placement {placement!r}; choose one of {', '.join(PLACEMENTS)} or give poses")
    else:
        poses = explicit(placement)
        if len(poses) != n:
            raise PlacementError(f"{len(poses)} explicit poses for {n} robots")
    inside = shapely.contains_xy(payload.polygon.buffer(footbot.RADIUS), poses[:, 0], poses[:, 1])
    if np.any(inside):
        raise PlacementError(f"robot {int(np.flatnonzero(inside)[0])} starts overlapping the payload")
    return poses
