"""Payload outlines: presets, validation, loading from JSON/YAML, and grasp candidates on the outline.

A payload is a simple polygon (convex or not) in its own frame, in metres, with a centre of mass (CoM) that may
differ from the area centroid. Validation leans on shapely; every rejection raises :class:`PayloadError` with a
sentence that names the problem.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import Point, Polygon
from shapely.validation import explain_validity

from . import footbot


class PayloadError(ValueError):
    """A payload description that cannot be used; the message names the problem."""


# how far outside the outline a CoM may lie before a payload *file* is rejected, as a fraction of the outline size
COM_OUTSIDE_TOLERANCE = 0.05


@dataclass(frozen=True)
class Payload:
    """A validated payload: ``vertices`` (k x 2, counter-clockwise, payload frame, m) and ``com`` (2,)."""

    name: str
    vertices: np.ndarray
    com: np.ndarray
    polygon: Polygon = field(repr=False, compare=False)

    @property
    def area(self) -> float:
        return float(self.polygon.area)

    @property
    def centroid(self) -> np.ndarray:
        c = self.polygon.centroid
        return np.array([c.x, c.y])

    @property
    def size(self) -> float:
        """Largest extent of the outline [m]."""
        x0, y0, x1, y1 = self.polygon.bounds
        return float(max(x1 - x0, y1 - y0))

    @property
    def is_convex(self) -> bool:
        return bool(abs(self.polygon.convex_hull.area - self.polygon.area) <= 1e-9 * max(self.polygon.area, 1e-12))

    def com_inside(self) -> bool:
        return bool(self.polygon.covers(Point(*self.com)))

    def outline_points(self, spacing: float) -> np.ndarray:
        """Points every ``spacing`` m along the outline (counter-clockwise from vertex 0), as grasp candidates."""
        return resample_ring(self.polygon.exterior, spacing)

    def robot_ring(self, clearance: float = 0.0, spacing: float = 0.02) -> np.ndarray:
        """Where a foot-bot's centre is when its rim touches the payload (the outline grown by the robot radius,
        plus ``clearance``), sampled every ``spacing`` m: the grasp candidates of planned methods."""
        grown = self.polygon.buffer(footbot.RADIUS + clearance, quad_segs=16)
        return resample_ring(grown.exterior, spacing)


def resample_ring(ring, spacing: float) -> np.ndarray:
    if not spacing > 0:
        raise PayloadError(f"outline spacing must be positive, got {spacing}")
    length = ring.length
    n = max(3, int(math.floor(length / spacing)))
    pts = [ring.interpolate(length * i / n) for i in range(n)]
    out = np.array([[p.x, p.y] for p in pts])
    if Polygon(out).exterior.is_ccw is False:
        out = out[::-1]
    return out


def make_payload(vertices, com=None, name: str = "custom", com_tolerance: float | None = COM_OUTSIDE_TOLERANCE) -> Payload:
    """Validate an outline and build a :class:`Payload`.

    ``com`` defaults to the area centroid. With ``com_tolerance`` set (payload files, the simulator), a CoM farther
    outside the outline than that fraction of its size is rejected; ``None`` allows any CoM (the planner answers
    such requests and says the CoM cannot be supported).
    """
    try:
        v = np.asarray(vertices, dtype=float)
    except (TypeError, ValueError) as exc:
        raise PayloadError(f"vertices must be a list of [x, y] pairs of numbers ({exc})") from None
    if v.ndim != 2 or v.shape[1] != 2:
        raise PayloadError(f"vertices must be a list of [x, y] pairs, got an array of shape {v.shape}")
    if len(v) >= 2 and np.allclose(v[0], v[-1]):
        v = v[:-1]  # a closed ring repeats its first vertex
    if len(v) < 3:
        raise PayloadError(f"a payload needs at least 3 vertices, got {len(v)}")
    if not np.all(np.isfinite(v)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(v), axis=1))[0])
        raise PayloadError(f"vertex {bad} is not finite (NaN or inf): {v[bad].tolist()}")
    d = np.linalg.norm(np.diff(np.vstack([v, v[:1]]), axis=0), axis=1)
    if np.any(d < 1e-12):
        raise PayloadError(f"vertices {int(np.argmin(d))} and {(int(np.argmin(d)) + 1) % len(v)} coincide")
    poly = Polygon(v)
    if np.linalg.matrix_rank(v - v.mean(axis=0), tol=1e-12) < 2:
        raise PayloadError("the outline has zero area (all vertices on a line)")
    if not poly.is_valid:
        raise PayloadError(f"the outline is not a simple polygon: {explain_validity(poly)}")
    if poly.area <= 1e-12:
        raise PayloadError("the outline has zero area")
    if not poly.exterior.is_ccw:
        v = v[::-1].copy()
        poly = Polygon(v)
    if com is None:
        c = poly.centroid
        com_arr = np.array([c.x, c.y])
    else:
        try:
            com_arr = np.asarray(com, dtype=float).reshape(-1)[:2]
        except (TypeError, ValueError) as exc:
            raise PayloadError(f"com must be [x, y] ({exc})") from None
        if com_arr.shape != (2,):
            raise PayloadError(f"com must be [x, y], got {com!r}")
        if not np.all(np.isfinite(com_arr)):
            raise PayloadError(f"com is not finite: {com_arr.tolist()}")
    if com_tolerance is not None:
        x0, y0, x1, y1 = poly.bounds
        size = max(x1 - x0, y1 - y0)
        out = poly.exterior.distance(Point(*com_arr)) if not poly.covers(Point(*com_arr)) else 0.0
        if out > com_tolerance * size:
            raise PayloadError(
                f"the CoM {com_arr.round(4).tolist()} is {out:.3f} m outside the outline "
                f"(more than {com_tolerance:.0%} of its size {size:.3f} m)")
    return Payload(name=name, vertices=v, com=com_arr, polygon=poly)


def scaled(payload: Payload, factor: float) -> Payload:
    """The payload enlarged ``factor`` times about its frame's origin (CoM with it), named e.g. ``cross-x4.5``."""
    if not (math.isfinite(factor) and factor > 0):
        raise PayloadError(f"payload scale must be a positive number, got {factor}")
    if factor == 1.0:
        return payload
    return make_payload(payload.vertices * factor, payload.com * factor, name=f"{payload.name}-x{factor:g}")


def beacon_range_for(payload: Payload, rab_range: float, starts=()) -> float:
    """The CoM beacon's range [m] for an enlarged payload: its farthest vertex plus ``rab_range``, so that every
    foot-bot that could hear a robot at the rim hears the beacon too; and, given the robots' start poses
    ``starts``, at least a robot's width beyond the farthest of them (the back rows of an 80-robot cluster start
    farther out than that, and never set off)."""
    reach = float(np.hypot(*(payload.vertices - payload.com).T).max()) + rab_range
    starts = np.asarray(starts, float)
    if starts.size:
        reach = max(reach, float(np.hypot(*(starts[:, :2] - payload.com).T).max()) + 2 * footbot.RADIUS)
    return reach


def _circle():
    a = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    return 0.5 * np.c_[np.cos(a), np.sin(a)]


def _square():
    s = 0.4
    return [[-s, -s], [s, -s], [s, s], [-s, s]]


def _cross():
    L, w = 0.5, 0.15   # half span, half arm width: 1.0 m across, arms 0.3 m wide
    return [[w, -w], [L, -w], [L, w], [w, w], [w, L], [-w, L], [-w, w], [-L, w], [-L, -w], [-w, -w], [-w, -L], [w, -L]]


def _peanut():
    # two discs of radius 0.3 m, centres 0.5 m apart, joined by their union: non-convex waist
    a = Point(-0.25, 0).buffer(0.3, quad_segs=16)
    b = Point(0.25, 0).buffer(0.3, quad_segs=16)
    return np.asarray(shapely.union(a, b).exterior.coords)[:-1]


# preset name -> its outline (payload frame, m): the launcher, the planner CLI and the experiments offer these
PRESETS: dict = {"circle": _circle, "square": _square, "cross": _cross, "peanut": _peanut}


def preset(name: str, com=None, scale: float = 1.0) -> Payload:
    """A preset (:data:`PRESETS`; the four of the paper are sized so that 10 foot-bots fit around them, perimeter
    2.9-4 m); ``scale`` enlarges it (:func:`scaled`) for larger swarms."""
    if scale != 1.0:
        return scaled(preset(name, com), scale)
    if name not in PRESETS:
        raise PayloadError(f"unknown payload preset {name!r}; choose one of {', '.join(PRESETS)}")
    return make_payload(PRESETS[name](), com, name=name)


def load_payload_file(path) -> Payload:
    """Load ``{vertices: [[x, y], ...], com: [x, y] (optional), name: ... (optional)}`` from JSON or YAML."""
    p = Path(path)
    try:
        text = p.read_text()
    except OSError as exc:
        raise PayloadError(f"cannot read payload file {p}: {exc.strerror}") from None
    try:
        if p.suffix.lower() == ".json":
            data = json.loads(text)
        else:
            import yaml
            data = yaml.safe_load(text)
    except Exception as exc:  # noqa: BLE001 - any parse error becomes one clear message
        raise PayloadError(f"{p}: not valid {'JSON' if p.suffix.lower() == '.json' else 'YAML'}: {exc}") from None
    if not isinstance(data, dict) or "vertices" not in data:
        raise PayloadError(f"{p}: expected a mapping with a 'vertices' list of [x, y] in metres (and optional 'com')")
    try:
        return make_payload(data["vertices"], data.get("com"), name=str(data.get("name", p.stem)))
    except PayloadError as exc:
        raise PayloadError(f"{p}: {exc}") from None


def payload_from_args(shape: str | None, path: str | None) -> Payload:
    """The payload a command line asks for: a file if given, else a preset (default 'cross')."""
    return load_payload_file(path) if path else preset(shape or "cross")
