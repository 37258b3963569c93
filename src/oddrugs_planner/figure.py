"""Picture of one grasp plan: payload, robots (discs at their centres, for foot-bot grasps), support polygon, CoM
and support centroid; axes in metres."""
from __future__ import annotations

import numpy as np

from swarm_core import footbot


def plot_plan(path, outline, com, positions, title="", centroid_method="points", contacts=None,
              radius: float = footbot.RADIUS):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle

    from swarm_core import support

    v = np.asarray(outline, float)
    chosen = np.asarray(positions, float).reshape(-1, 2)
    fig, ax = plt.subplots(figsize=(5, 5))
    ring = np.vstack([v, v[:1]])
    ax.plot(ring[:, 0], ring[:, 1], "-", color="0.4", lw=1.2, label="payload")
    hull = support.hull_vertices(chosen)
    if len(hull) >= 3:
        h = np.vstack([hull, hull[:1]])
        ax.fill(h[:, 0], h[:, 1], alpha=0.15, color="tab:blue", label="support polygon")
    if contacts is not None:
        for (x, y) in chosen:
            ax.add_patch(Circle((x, y), radius, fill=False, color="tab:blue", lw=1))
        cp = np.asarray(contacts, float).reshape(-1, 2)
        ax.plot(cp[:, 0], cp[:, 1], ".", color="tab:orange", ms=5, label="contact points")
    ax.plot(chosen[:, 0], chosen[:, 1], "o", color="tab:blue", ms=4 if contacts is not None else 8, label="robots")
    c = support.support_centroid(chosen, centroid_method)
    ax.plot(*com, "x", color="tab:red", ms=10, mew=2, label="CoM")
    ax.plot(*c, "+", color="tab:green", ms=12, mew=2, label="support centroid")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or f"{len(chosen)} robots, CoM error {support.com_error(chosen, com, centroid_method):.4g} m")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
