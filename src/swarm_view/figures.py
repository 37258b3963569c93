"""The paper's two kinds of figure, drawn from a recorded run (pure: matplotlib, Agg backend)."""
from __future__ import annotations

import math

import numpy as np

from swarm_core import footbot, support
from swarm_core.units import stamp_to_s


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _world_outline(d, state):
    pp = state.payload_pose
    c, s = math.cos(pp.theta), math.sin(pp.theta)
    return d.polygon @ np.array([[c, s], [-s, c]]) + (pp.x, pp.y)


def trails(d, upto=None) -> dict:
    """Each robot's path (world x, y) over the recorded states, up to sim time ``upto`` (all when None)."""
    out: dict = {}
    for s in d.states:
        if upto is not None and stamp_to_s(s.header.stamp.sec, s.header.stamp.nanosec) > upto + 1e-9:
            break
        for name, p in zip(s.robots, s.poses):
            out.setdefault(name, []).append((p.x, p.y))
    return {k: np.asarray(v) for k, v in out.items()}


def draw_configuration(ax, d, state, title="", paths: dict | None = None, names: bool = True):
    """Robots and their support polygon on the payload (the paper's Figs. 3-6, 11-12), axes in metres; ``paths``:
    robot -> its trajectory, drawn faded; ``names``: label each robot."""
    from matplotlib.patches import Circle
    if d.polygon is not None:
        ring = _world_outline(d, state)
        ax.fill(*np.vstack([ring, ring[:1]]).T, color="0.85", ec="0.4", lw=1, label="payload")
    for k, xy_path in enumerate((paths or {}).values()):
        ax.plot(*xy_path.T, "-", color="tab:blue", alpha=0.25, lw=0.8, label="trajectories" if k == 0 else None)
    xy = np.array([[p.x, p.y] for p in state.poses])
    contact = np.asarray(state.contact, bool)
    failed = np.asarray(state.failed, bool)
    status = list(state.status) if len(getattr(state, "status", [])) else [0] * len(xy)
    for (x, y), p, c, f, name, st in zip(xy, state.poses, contact, failed, state.robots, status):
        if st in (2, 3):                    # removed, or not joined yet: not on the field
            continue
        col = "tab:red" if f else ("tab:blue" if c else "tab:gray")
        ax.add_patch(Circle((x, y), footbot.RADIUS, fc=col, ec="k", lw=0.5, alpha=0.8))
        ax.plot([x, x + footbot.RADIUS * math.cos(p.theta)], [y, y + footbot.RADIUS * math.sin(p.theta)], "k-", lw=0.8)
        if names:
            ax.annotate(name, (x, y), xytext=(0, footbot.RADIUS * 0 + 9), textcoords="offset points", ha="center",
                        fontsize=6, color="0.15")
    if contact.sum() >= 3:
        h = support.hull_vertices(xy[contact])
        ax.fill(*np.vstack([h, h[:1]]).T, fill=False, ec="tab:blue", ls="--", lw=1, label="support polygon")
    if contact.any():
        ax.plot(*support.support_centroid(xy[contact]), "+", color="tab:green", ms=12, mew=2, label="support centroid")
    ax.plot(state.com.x, state.com.y, "x", color="tab:red", ms=10, mew=2, label="CoM")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]", fontsize=8)
    ax.set_ylabel("y [m]", fontsize=8)
    ax.set_title(title or f"t = {stamp_to_s(state.header.stamp.sec, state.header.stamp.nanosec):.1f} s, "
                          f"CoM error {state.com_error * 100:.2f} cm")


def plot_run(d, path, title=""):
    """Final configuration beside CoM error over time (the paper's Figs. 7-10)."""
    plt = _plt()
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.8), gridspec_kw={"width_ratios": [1, 1.3]})
    draw_configuration(a, d, d.final, paths=trails(d) if d.states else None)
    a.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=7, framealpha=0.8)
    plot_error(b, d)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_error(ax, d, label=None, color=None):
    """The CoM error over time, both metrics: the robots carrying (solid) and the paper's, every live robot
    (dashed, same colour)."""
    err = np.where(np.isfinite(d.com_error), d.com_error, np.nan) * 100
    line, = ax.plot(d.t, err, color=color, label=f"{label}, carrying" if label else "robots carrying", lw=1.2)
    live = getattr(d, "live_com_error", np.zeros(0))
    if len(live) == len(d.t):
        ax.plot(d.t, np.where(np.isfinite(live), live, np.nan) * 100, color=line.get_color(), ls="--", lw=0.9,
                label=f"{label}, paper's (every live robot)" if label else "paper's metric (every live robot)")
    if label is None:
        v = d.viable
        if v.any():
            ax.fill_between(d.t, 0, np.nanmax(err) if np.isfinite(np.nanmax(err)) else 1, where=v, color="tab:green",
                            alpha=0.08, step="post", label="viable")
        if math.isfinite(d.disperse_t):
            ax.axvline(d.disperse_t, color="0.5", ls=":", label="dispersion starts")
        for k, e in enumerate(getattr(d, "events", [])):
            ax.axvline(e["t"], color="tab:red", ls="-", lw=0.8, alpha=0.6, label="faults" if k == 0 else None)
            ax.annotate(f"{e['robot']} {e['kind']}", (e["t"], 1.0), xycoords=("data", "axes fraction"),
                        rotation=90, va="top", ha="right", fontsize=6, color="tab:red")
        for cm, ls in ((1.0, "--"), (3.0, "-.")):
            ax.axhline(cm, color="0.35", ls=ls, lw=0.8, label=f"{cm:g} cm")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="upper right", framealpha=0.8)
    ax.set_yscale("log")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("CoM error [cm]")
    ax.grid(True, which="both", alpha=0.3)


def animate_run(d, path, every=0.25, speed=1.0):
    """The run as an animation at ``speed`` times its real pace (a frame every ``every`` sim seconds), each frame
    stamped with its sim time, with the robots' trajectories so far."""
    plt = _plt()
    fps = max(1, round(speed / every))
    from matplotlib.animation import FuncAnimation
    states = d.states
    if not states:
        raise ValueError("no states to animate")
    times = np.array([stamp_to_s(s.header.stamp.sec, s.header.stamp.nanosec) for s in states])
    picks = [int(np.searchsorted(times, t)) for t in np.arange(times[0], times[-1] + 1e-9, every)]
    xy = np.array([[p.x, p.y] for s in states for p in s.poses])
    lo, hi = xy.min(axis=0) - 0.2, xy.max(axis=0) + 0.2
    fig, ax = plt.subplots(figsize=(5, 5))

    def frame(i):
        ax.clear()
        st = states[min(picks[i], len(states) - 1)]
        t = stamp_to_s(st.header.stamp.sec, st.header.stamp.nanosec)
        draw_configuration(ax, d, st, paths=trails(d, upto=t))
        ax.text(0.02, 0.02, f"t = {t:5.1f} s", transform=ax.transAxes, fontsize=9, family="monospace")
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])

    anim = FuncAnimation(fig, frame, frames=len(picks))
    anim.save(path, writer=animation_writer(path, fps))
    plt.close(fig)


class AnimationError(ValueError):
    pass


def animation_writer(path, fps: int = 10):
    """The matplotlib writer for ``path``: .gif (Pillow) or .mp4 (ffmpeg, when installed); a clear error otherwise."""
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib import animation
    suffix = str(path).lower().rsplit(".", 1)[-1] if "." in str(path) else ""
    if suffix == "gif":
        return animation.PillowWriter(fps=fps)
    if suffix == "mp4":
        if not animation.writers.is_available("ffmpeg"):
            raise AnimationError(f"{path}: an .mp4 needs ffmpeg, which is not installed (apt install ffmpeg), or "
                                 "write a .gif")
        return animation.FFMpegWriter(fps=fps)
    raise AnimationError(f"{path}: animations are .gif or .mp4")
