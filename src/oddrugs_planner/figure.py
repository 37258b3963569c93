"""Picture of one grasp plan: payload, candidates, chosen vertices, support polygon, CoM and centroid."""
from __future__ import annotations

import numpy as np


def plot_plan(path, vertices, com, indices, title="", centroid_method="points"):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from swarm_core import support

    v = np.asarray(vertices, float)
    chosen = v[list(indices)]
    fig, ax = plt.subplots(figsize=(5, 5))
    ring = np.vstack([v, v[:1]])
    ax.plot(ring[:, 0], ring[:, 1], "-", color="0.6", lw=1, label="payload")
    ax.plot(v[:, 0], v[:, 1], ".", color="0.75", ms=3)
    hull = support.hull_vertices(chosen)
    if len(hull) >= 3:
        h = np.vstack([hull, hull[:1]])
        ax.fill(h[:, 0], h[:, 1], alpha=0.15, color="tab:blue", label="support polygon")
    ax.plot(chosen[:, 0], chosen[:, 1], "o", color="tab:blue", ms=8, label="robots")
    c = support.support_centroid(chosen, centroid_method)
    ax.plot(*com, "x", color="tab:red", ms=10, mew=2, label="CoM")
    ax.plot(*c, "+", color="tab:green", ms=12, mew=2, label="support centroid")
    ax.set_aspect("equal")
    ax.set_title(title or f"{len(chosen)} robots, CoM error {support.com_error(chosen, com, centroid_method):.4g}")
    ax.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
