"""What a viewer (Foxglove, RViz) draws of one tick, as plain data (pure: no rclpy).

* :func:`tf_transforms`: ``world -> <robot>/base_link`` for every robot and ``world -> payload``, for ``/tf``;
  :func:`static_transforms`: ``payload -> payload/com`` (the CoM in the payload frame), for the latched
  ``/tf_static``. Tuples as :func:`swarm_core.cdr.encode_tf_message` takes them.
* :func:`markers`: the scene in the ``world`` frame for ``/swarm/markers`` (visualization_msgs/MarkerArray): the
  payload outline, each robot as a disc coloured by its agent's state with its name and heading, the support polygon,
  the CoM and the support centroid, and the planned slots when there are any. The node turns each :class:`Marker`
  into a ``visualization_msgs/Marker`` one field for one field.

The frames follow REP-103/105: ``world`` is the fixed frame (x, y in metres, z up), each robot's ``base_link`` is
at its centre with x forwards, and the laser scans of the proximity ring are stamped in that frame.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from swarm_core import footbot, support

WORLD = "world"
PAYLOAD = "payload"
COM = "payload/com"
NS = ("payload", "robots", "names", "headings", "support", "com", "centroid", "slots", "goal", "path")

# agent state name -> RGBA (the viewer's legend is in the README); an unknown or unheard agent is grey
STATE_COLORS = {
    "ALIGN": (0.55, 0.55, 0.95, 1.0), "APPROACH": (0.30, 0.45, 0.95, 1.0), "READY": (0.95, 0.80, 0.20, 1.0),
    "DISPERSE": (0.95, 0.50, 0.10, 1.0), "WALL_FOLLOW": (0.75, 0.35, 0.85, 1.0), "STEP": (0.95, 0.35, 0.55, 1.0),
    "REFINE": (0.20, 0.75, 0.75, 1.0), "DONE": (0.20, 0.70, 0.30, 1.0), "GOTO_SLOT": (0.40, 0.60, 0.95, 1.0),
    "HOLD": (0.25, 0.65, 0.35, 1.0), "FAILED": (0.85, 0.10, 0.10, 1.0), "TRANSPORT": (0.10, 0.35, 0.70, 1.0),
    "ARRIVED": (0.05, 0.45, 0.20, 1.0),
}
UNKNOWN = (0.6, 0.6, 0.6, 1.0)
FAILED_ROBOT = STATE_COLORS["FAILED"]


def base_link(robot: str) -> str:
    return f"{robot}/base_link"


def yaw_quaternion(yaw: float) -> tuple[float, float, float, float]:
    return 0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)


def tf_transforms(stamp, names, poses, payload_pose) -> list:
    """This tick's /tf: every robot's base_link and the payload frame, in ``world``."""
    out = [(stamp, WORLD, base_link(n), (float(x), float(y), 0.0), yaw_quaternion(float(a)))
           for n, (x, y, a) in zip(names, poses)]
    px, py, pa = (float(v) for v in payload_pose)
    out.append((stamp, WORLD, PAYLOAD, (px, py, 0.0), yaw_quaternion(pa)))
    return out


def static_transforms(stamp, com_in_payload) -> list:
    """The latched /tf_static: the CoM frame, fixed in the payload frame."""
    return [(stamp, PAYLOAD, COM, (float(com_in_payload[0]), float(com_in_payload[1]), 0.0), (0.0, 0.0, 0.0, 1.0))]


@dataclass
class Marker:
    ns: str
    id: int
    kind: str                               # "cylinder", "arrow", "text", "line_strip", "sphere"
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    yaw: float = 0.0
    scale: tuple = (1.0, 1.0, 1.0)
    color: tuple = (1.0, 1.0, 1.0, 1.0)
    points: list = field(default_factory=list)      # [(x, y, z), ...] for line strips and arrows
    text: str = ""


def _closed(ring) -> list:
    pts = [(float(x), float(y), 0.0) for x, y in ring]
    return pts + pts[:1]


def markers(names, poses, contact, failed, outline_world, com, states: dict | None = None, slots=None,
            present=None, goal=None, path=None) -> list:
    """The scene of one tick, every marker in ``world``; ``states``: robot -> its agent's state name; robots not
    ``present`` (removed, not joined yet) are not drawn; ``goal``: the transport goal (x, y), ``path``: the CoM's
    way so far [(x, y), ...]."""
    states = states or {}
    present = np.ones(len(names), bool) if present is None else np.asarray(present, bool)
    r = footbot.RADIUS
    out = [Marker("payload", 0, "line_strip", scale=(0.01, 0, 0), color=(0.2, 0.2, 0.2, 1.0),
                  points=_closed(outline_world))]
    for i, (n, (x, y, a)) in enumerate(zip(names, poses)):
        if not present[i]:
            continue
        col = FAILED_ROBOT if failed[i] else STATE_COLORS.get(states.get(n, ""), UNKNOWN)
        if not contact[i]:
            col = (*col[:3], 0.55)                         # not carrying: drawn lighter
        out.append(Marker("robots", i, "cylinder", x, y, 0.025, a, (2 * r, 2 * r, 0.05), col))
        out.append(Marker("names", i, "text", x, y, 0.12, scale=(0, 0, 0.06), color=(0.1, 0.1, 0.1, 1.0), text=n))
        tip = (x + 1.2 * r * math.cos(a), y + 1.2 * r * math.sin(a), 0.06)
        out.append(Marker("headings", i, "arrow", scale=(0.012, 0.025, 0.025), color=(0.1, 0.1, 0.1, 1.0),
                          points=[(x, y, 0.06), tip]))
    xy = np.asarray(poses, float)[:, :2] if len(poses) else np.zeros((0, 2))
    on = np.asarray(contact, bool) & ~np.asarray(failed, bool) & present
    hull = support.hull_vertices(xy[on]) if on.sum() >= 3 else xy[on]
    out.append(Marker("support", 0, "line_strip", scale=(0.008, 0, 0), color=(0.1, 0.4, 0.9, 1.0),
                      points=_closed(hull) if len(hull) >= 3 else [(float(p[0]), float(p[1]), 0.0) for p in hull]))
    out.append(Marker("com", 0, "sphere", float(com[0]), float(com[1]), 0.03, scale=(0.04, 0.04, 0.04),
                      color=(0.9, 0.1, 0.1, 1.0)))
    if on.any():
        c = support.support_centroid(xy[on])
        out.append(Marker("centroid", 0, "sphere", float(c[0]), float(c[1]), 0.03, scale=(0.03, 0.03, 0.03),
                          color=(0.1, 0.7, 0.2, 1.0)))
    if goal is not None:
        out.append(Marker("goal", 0, "cylinder", float(goal[0]), float(goal[1]), 0.002, scale=(0.2, 0.2, 0.004),
                          color=(0.95, 0.75, 0.1, 0.6)))
    if path is not None and len(path) >= 2:
        out.append(Marker("path", 0, "line_strip", scale=(0.006, 0, 0), color=(0.9, 0.1, 0.1, 0.8),
                          points=[(float(x), float(y), 0.0) for x, y in path]))
    for k, (sx, sy) in enumerate(slots if slots is not None else []):
        out.append(Marker("slots", k, "cylinder", float(sx), float(sy), 0.002, scale=(2 * r, 2 * r, 0.004),
                          color=(0.3, 0.3, 0.3, 0.35)))
    return out


MARKER_TYPES = {"arrow": 0, "sphere": 2, "cylinder": 3, "line_strip": 4, "text": 9}   # visualization_msgs/Marker
ADD, DELETEALL = 0, 3


def wire(markers) -> list:
    """The markers as :func:`swarm_core.cdr.encode_marker_array` takes them, after a DELETEALL: what is no longer
    drawn (the centroid once no robot carries) disappears from the viewer."""
    out = [("", 0, 0, DELETEALL, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0), [], "")]
    for m in markers:
        out.append((m.ns, m.id, MARKER_TYPES[m.kind], ADD, (m.x, m.y, m.z, *yaw_quaternion(m.yaw)),
                    tuple(float(v) for v in m.scale), tuple(float(v) for v in m.color), m.points, m.text))
    return out
