"""Where a foot-bot can grasp a payload: the candidates of an executable plan (pure: numpy, shapely).

A robot of radius R grasping the payload with a gap ``clearance`` has its centre on the payload's outline grown by
R + clearance. Every point of that grown outline is at exactly that distance from the payload, so a disc there
touches it (within the clearance) and never overlaps it, also in the inner corners of non-convex shapes, where the
grown outline rounds the corner instead of reaching into it. Two robots need their centres at least
2R + clearance apart.
"""
from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import Polygon

from swarm_core import footbot
from swarm_core.payload import resample_ring

GROW_SEGMENTS = 16          # shapely quad_segs of the grown outline's arcs (chord error < 0.2 mm at R = 8.5 cm)
DEFAULT_CANDIDATES = 128    # as the reference code's discretizations: enough positions, and a random walk of 1000
#                             steps still spreads over them
DENSE_CANDIDATES = 512      # when n robots do not fit on the default candidates (a tight packing), these many
DEFAULT_RADIUS = footbot.RADIUS
DEFAULT_CLEARANCE = 0.01


def spacing_for(radius: float, clearance: float) -> float:
    """The smallest distance between two robot centres: two radii and the clearance."""
    return 2 * radius + clearance


def candidates(outline, radius: float = DEFAULT_RADIUS, clearance: float = DEFAULT_CLEARANCE,
               spacing: float = 0.0, count: int = DEFAULT_CANDIDATES) -> tuple[np.ndarray, np.ndarray]:
    """Robot centres round the payload ``outline`` (k x 2, counter-clockwise) and, for each, the point of the payload
    it touches. ``spacing`` > 0: one every ``spacing`` m along the grown outline; else ``count`` evenly spaced."""
    poly = Polygon(np.asarray(outline, float))
    grown = poly.buffer(radius + clearance, quad_segs=GROW_SEGMENTS)
    ring = grown.exterior
    if spacing > 0:
        centres = resample_ring(ring, spacing)
    else:
        centres = resample_ring(ring, ring.length / count)[:count]
    # every candidate must touch without overlapping (a guard: true by construction of the buffer)
    d = shapely.distance(poly, shapely.points(centres))
    keep = (d >= radius - 1e-9) & (d <= radius + clearance + 1e-3)
    centres = centres[keep]
    contacts = np.array([[q.x, q.y] for q in (poly.exterior.interpolate(poly.exterior.project(shapely.Point(c)))
                                              for c in centres)]).reshape(-1, 2)
    return centres, contacts


def pairwise_distances(points: np.ndarray) -> np.ndarray:
    """k x k distances between the rows of ``points`` (k x 2)."""
    return np.hypot(*(points[:, None, :] - points[None, :, :]).transpose(2, 0, 1))


def greedy_fit(centres: np.ndarray, spacing: float, starts: int = 16) -> list:
    """A large set of candidates pairwise at least ``spacing`` apart, placed greedily along the ring from several
    starting points (the best kept): how many robots fit, and a feasible placement for any n up to that."""
    k = len(centres)
    if k == 0:
        return []
    ok = pairwise_distances(centres) >= spacing - 1e-12
    best: list = []
    for s in np.unique(np.linspace(0, k, min(starts, k), endpoint=False).astype(int)):
        chosen: list = []
        free = np.ones(k, bool)
        for i in np.r_[s:k, 0:s]:
            if free[i]:
                chosen.append(int(i))
                free &= ok[i]
        if len(chosen) > len(best):
            best = chosen
    return best


def perimeter_bound(centres: np.ndarray, spacing: float) -> int:
    """No more than this many robots fit: consecutive ones along the closed grown outline are at least ``spacing``
    apart in a straight line, so at least that far along it."""
    if len(centres) < 2 or spacing <= 0:
        return len(centres)
    length = float(np.hypot(*(np.roll(centres, -1, axis=0) - centres).T).sum())
    return max(1, math.floor(length / spacing + 1e-9))


def fit_count(outline, radius: float = DEFAULT_RADIUS, clearance: float = DEFAULT_CLEARANCE,
              count: int = DENSE_CANDIDATES) -> int:
    """How many robots fit round ``outline`` touching it, 2 radius + clearance apart (placed along ``count``
    dense candidates, as the planner places a tight swarm; never more than ``count``)."""
    centres, _ = candidates(outline, radius, clearance, count=count)
    return len(greedy_fit(centres, spacing_for(radius, clearance)))


def candidates_for(robots: int, room: float = 1.25) -> int:
    """Dense candidates enough to place ``robots`` with ``room`` (twice as many as that; the planner's 512 up to 204
    robots, as always)."""
    return max(DENSE_CANDIDATES, 2 * math.ceil(robots * room))


def scale_to_fit(vertices, robots: int, room: float = 1.25) -> float:
    """The smallest scale (a multiple of 0.5, at least 1) at which ``robots`` foot-bots fit round the outline
    ``vertices`` with ``room`` times the rim they need, so that they can still move between each other."""
    v = np.asarray(vertices, float)
    f = 1.0
    count = candidates_for(robots, room)
    while fit_count(v * f, count=count) < math.ceil(robots * room) and f < 100:
        f += 0.5
    return f


def auto_scale(vertices, robots: int) -> float:
    """``--scale auto``: 1 when ``robots`` fit round the outline as it is, else :func:`scale_to_fit`."""
    if robots <= fit_count(np.asarray(vertices, float), count=candidates_for(robots)):
        return 1.0
    return scale_to_fit(vertices, robots)
