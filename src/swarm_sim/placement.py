"""Initial robot poses around a payload: ``cluster`` (the hard case), ``ring`` (random, 0.3-0.8 m out), ``near``
(random, a short distance outside the payload: the band of the paper's Fig. 2, but robots may bunch on one side),
``around`` (the paper's Fig. 2 read strictly: one robot per sector of 360°/n all round the payload, jittered, at the
``near`` gap), or explicit."""
from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import Point

from swarm_core import footbot
from swarm_core.payload import Payload

PLACEMENTS = ("cluster", "ring", "near", "around")
NEAR_GAP = (0.2, 0.5)        # [m] rim-to-payload distances of the ``near`` placement (the paper's Fig. 2, judged)
AROUND_JITTER = 0.5          # ``around``: a robot's angle lies within the middle half of its sector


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


def _beyond(payload: Payload, centre, angle: float, clearance: float) -> np.ndarray:
    """The point on the ray from ``centre`` at ``angle`` that lies ``clearance`` m from the outline, past the ray's
    last way out of it (bisection on the distance to the payload)."""
    u = np.array([math.cos(angle), math.sin(angle)])
    far = 2 * payload.size + clearance + 1.0
    ray = shapely.LineString([centre, centre + far * u])
    exits = ray.intersection(payload.polygon.exterior)
    pts = [np.array(g.coords[0]) for g in getattr(exits, "geoms", [exits])] if not exits.is_empty else [centre]
    lo = max(float(np.dot(p - centre, u)) for p in pts)
    hi = lo + clearance + payload.size
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        if payload.polygon.distance(Point(*(centre + mid * u))) < clearance:
            lo = mid
        else:
            hi = mid
    return centre + hi * u


def around(payload: Payload, n: int, rng: np.random.Generator, near: float = NEAR_GAP[0], far: float = NEAR_GAP[1],
           jitter: float = AROUND_JITTER, max_tries: int = 200) -> np.ndarray:
    """One robot per sector of 360°/n round the outline's centroid (sectors turned by a random offset), its angle
    jittered within the middle ``jitter`` of its sector, its rim a random ``near``-``far`` m from the payload, facing
    a random way; a robot that would overlap one placed before is drawn again."""
    centre = payload.centroid
    offset = rng.uniform(0, 2 * math.pi)
    width = 2 * math.pi / n
    out: list[tuple[float, float, float]] = []
    for k in range(n):
        for _ in range(max_tries):
            angle = offset + (k + 0.5 + jitter * rng.uniform(-0.5, 0.5)) * width
            x, y = _beyond(payload, centre, angle, footbot.RADIUS + rng.uniform(near, far))
            if all(math.hypot(x - a, y - b) >= 2 * footbot.RADIUS + 0.02 for a, b, _ in out):
                out.append((x, y, rng.uniform(-math.pi, math.pi)))
                break
        else:
            raise PlacementError(f"could not place {n} robots one per sector {near}-{far} m round the payload; use "
                                 "fewer robots, a wider gap (--near-gap) or the near placement")
    return np.array(out)


def explicit(poses) -> np.ndarray:
    p = np.asarray(poses, dtype=float)
    if p.ndim != 2 or p.shape[1] not in (2, 3) or not np.all(np.isfinite(p)):
        raise PlacementError("explicit poses must be finite [x, y] or [x, y, yaw] rows")
    if p.shape[1] == 2:
        p = np.c_[p, np.zeros(len(p))]
    return p


def initial_poses(payload: Payload, n: int, placement, seed: int, near_gap=NEAR_GAP) -> np.ndarray:
    """``near_gap``: (min, max) rim-to-payload distance [m] of the ``near`` and ``around`` placements."""
    rng = np.random.default_rng([seed, 7])
    if isinstance(placement, str):
        if placement == "cluster":
            poses = cluster(payload, n, rng)
        elif placement == "ring":
            poses = ring(payload, n, rng)
        elif placement in ("near", "around"):
            lo, hi = (float(x) for x in near_gap)
            if not 0 <= lo <= hi:
                raise PlacementError(f"the {placement} placement's gap must be 0 <= min <= max, got {lo}, {hi}")
            poses = (ring if placement == "near" else around)(payload, n, rng, near=lo, far=hi)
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
