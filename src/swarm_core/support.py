"""The single implementation of the support metrics: CoM error, viability, stability margin and load shares.

Definitions (all in one frame, metres):

* **Support points** ``P = {p_1..p_n}``: where the robots carry the payload. In the simulator these are the centres of
  the robots touching the payload (the load reaches the ground through each robot's wheels, centred on its axis);
  in the planner, the chosen outline vertices.
* **Support centroid** (``method="points"``, the project's definition): the mean of the support points,
  ``p̄ = (1/n) Σ p_i``. It is the point about which equal forces balance: equal load shares are possible exactly
  when the CoM is at ``p̄`` (see :func:`load_shares`).
* ``method="hull"``: the public OddRuGS reference code's variant, the mean of the *vertices of the convex hull* of
  ``P`` (interior support points are ignored). Offered for comparison; it is not what load sharing balances.
* **CoM error**: ``|c - centroid|``.
* **Viable**: the CoM lies in the convex hull of ``P`` (closed set), so the payload can be held without tipping.
* **Stability margin**: signed distance from the CoM to the hull's boundary, positive inside.
* **Load shares**: the payload is a rigid plate of weight 1 on ``n`` equal compliant vertical supports. Force and
  moment balance are ``Σ f_i = 1`` and ``Σ f_i p_i = c``; with equal stiffness the forces are the minimum-norm
  solution of that linear system (the pseudo-inverse). Then ``f_i = 1/n + (p_i - p̄)ᵀ S⁺ (c - p̄)`` with
  ``S = Σ (p_i - p̄)(p_i - p̄)ᵀ``: exactly ``1/n`` each when the CoM error is zero; a negative share means that
  support would have to pull down, i.e. the CoM is not supported. For collinear points the moment equation is
  solved in the least-squares sense.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from shapely.geometry import MultiPoint, Point, Polygon

CENTROID_METHODS = ("points", "hull")


def _as_points(points) -> np.ndarray:
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    return p


def hull_vertices(points) -> np.ndarray:
    """Vertices of the convex hull of ``points`` (all points if fewer than 3 or collinear)."""
    p = _as_points(points)
    if len(p) < 3:
        return p
    hull = MultiPoint(p).convex_hull
    if isinstance(hull, Polygon):
        return np.asarray(hull.exterior.coords)[:-1]
    return np.asarray(hull.coords)


def support_centroid(points, method: str = "points") -> np.ndarray:
    """The support centroid of ``points`` by ``method`` (see the module doc)."""
    p = _as_points(points)
    if len(p) == 0:
        return np.array([np.nan, np.nan])
    if method == "points":
        return p.mean(axis=0)
    if method == "hull":
        return hull_vertices(p).mean(axis=0)
    raise ValueError(f"unknown centroid method {method!r}; choose one of {', '.join(CENTROID_METHODS)}")


def com_error(points, com, method: str = "points") -> float:
    """Distance from ``com`` to the support centroid [m]; NaN without support points."""
    c = support_centroid(points, method)
    return float(np.hypot(*(c - np.asarray(com, dtype=float)))) if np.all(np.isfinite(c)) else float("nan")


def stability_margin(points, com) -> float:
    """Signed distance from ``com`` to the boundary of the convex hull of ``points`` (positive inside) [m].

    A hull of fewer than 3 non-collinear points has no inside: the margin is minus the distance to it."""
    p = _as_points(points)
    if len(p) == 0:
        return float("nan")
    c = Point(float(com[0]), float(com[1]))
    hull = MultiPoint(p).convex_hull if len(p) > 1 else Point(*p[0])
    if isinstance(hull, Polygon):
        d = hull.exterior.distance(c)
        return float(d if hull.covers(c) else -d)
    return -float(hull.distance(c))


def is_viable(points, com) -> bool:
    """The CoM lies in the (closed) convex hull of the support points."""
    m = stability_margin(points, com)
    return bool(np.isfinite(m) and m >= -1e-12)


def load_shares(points, com) -> np.ndarray:
    """Per-support fraction of the weight (sums to 1), minimum-norm force distribution (see the module doc)."""
    p = _as_points(points)
    n = len(p)
    if n == 0:
        return np.zeros(0)
    a = np.vstack([np.ones(n), p[:, 0], p[:, 1]])          # 3 x n: force and the two moment equations
    b = np.array([1.0, float(com[0]), float(com[1])])
    # centre the moment rows on the mean so the least-squares split between rows does not depend on the frame
    mean = p.mean(axis=0)
    a_c = a.copy()
    a_c[1:] -= mean[:, None]
    b_c = b.copy()
    b_c[1:] -= mean
    f, *_ = np.linalg.lstsq(a_c, b_c, rcond=1e-10)
    # the force equation must hold exactly: project the tiny residual of rank-deficient cases back onto it
    return f + (1.0 - f.sum()) / n


def load_spread(shares) -> float:
    """Largest minus smallest load share (0 = perfectly equal); NaN without shares."""
    s = np.asarray(shares, dtype=float)
    return float(s.max() - s.min()) if len(s) else float("nan")


@dataclass(frozen=True)
class SupportMetrics:
    centroid: np.ndarray
    com_error: float
    viable: bool
    stability_margin: float
    load_shares: np.ndarray
    load_spread: float


def evaluate(points, com, method: str = "points") -> SupportMetrics:
    """Every metric of one support configuration."""
    p = _as_points(points)
    shares = load_shares(p, com)
    margin = stability_margin(p, com)
    return SupportMetrics(
        centroid=support_centroid(p, method),
        com_error=com_error(p, com, method),
        viable=bool(np.isfinite(margin) and margin >= -1e-12),
        stability_margin=margin,
        load_shares=shares,
        load_spread=load_spread(shares),
    )


def single_failure(points, com, method: str = "points") -> tuple[float, float]:
    """The support after losing any one robot: (worst CoM error [m], worst stability margin [m]) over the n
    configurations of n - 1 robots; (inf, -inf) for fewer than 2 robots (nothing is left)."""
    p = _as_points(points)
    if len(p) < 2:
        return math.inf, -math.inf
    worst_e, worst_m = 0.0, math.inf
    for i in range(len(p)):
        rest = np.delete(p, i, axis=0)
        worst_e = max(worst_e, com_error(rest, com, method))
        worst_m = min(worst_m, stability_margin(rest, com))
    return worst_e, worst_m


def com_reach(vertices, com, n: int, radius: float, clearance: float = 0.0, spacing: float = 0.002,
              directions: int = 360) -> float:
    """How close any support of ``n`` discs of ``radius`` round the polygon ``vertices`` can bring its centroid to
    ``com``, as a signed distance [m]: > 0 is a lower bound on the CoM error of every such support (no distribution
    of n robots balances the payload); <= 0, minus the value is how deep the CoM lies inside the centroids that the
    bound allows (a margin). NaN when n discs do not fit round the outline at all.

    The discs' centres lie on the outline grown by ``radius + clearance`` and are at least ``2 radius`` apart along
    it, so the relaxation lets any density of at most one centre per ``2 radius`` of that ring. Its centroids form
    a convex set whose support function in a direction ``u`` is the mean projection of the ``n`` densest-packed
    centres farthest along ``u``; the distance from ``com`` to the set is the largest ``com . u - h(u)``."""
    ring = Polygon(np.asarray(vertices, float)).buffer(radius + clearance, join_style=1).exterior
    k = max(8, int(ring.length / spacing))
    pts = np.array([ring.interpolate(i * ring.length / k).coords[0] for i in range(k)])
    per = ring.length / k / (2 * radius)            # robots per sample at full density
    fill = n / per                                  # samples filled
    whole = int(fill)
    if whole >= k:
        return math.nan
    a = np.linspace(0.0, 2 * math.pi, directions, endpoint=False)
    u = np.stack([np.cos(a), np.sin(a)], axis=1)
    proj = -np.sort(-(u @ pts.T), axis=1)            # each direction's samples, farthest first
    h = (proj[:, :whole].sum(axis=1) + proj[:, whole] * (fill - whole)) * per / n
    return float(np.max(u @ np.asarray(com, float) - h))


def objective(points, com, objective_name: str = "com", method: str = "points") -> float:
    """The planners' objectives: ``com`` = CoM error [m]; ``load`` = load-share spread; ``robust`` = the worst CoM
    error after losing any one robot [m]."""
    if objective_name == "com":
        return com_error(points, com, method)
    if objective_name == "load":
        return load_spread(load_shares(points, com))
    if objective_name == "robust":
        return single_failure(points, com, method)[0]
    raise ValueError(f"unknown objective {objective_name!r}; choose 'com', 'load' or 'robust'")


__all__ = [
    "CENTROID_METHODS", "SupportMetrics", "com_error", "com_reach", "evaluate", "hull_vertices", "is_viable", "load_shares",
    "load_spread", "objective", "single_failure", "stability_margin", "support_centroid",
]
