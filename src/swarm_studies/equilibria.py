"""Where can the slide dispersion (Eq. 1 projected on the payload) leave the swarm? Its settled states, by
optimisation (pure).

Everything here is about the **slide** (``dispersion: slide``), this project's constrained reading of the paper's
dispersion. The paper's own reading (``dispersion: step``: a step along the full F_i, a wall-follow and a re-approach
along the beacon's bearing) can leave these states; its outcomes are measured by runs (``swarm-experiments``), not
bounded here.

Eq. 1's force on robot i, ``F_i = b/d_ip² v̂_pi + Σ_j a/d_ij² v̂_ji``, is minus the gradient of the potential

    U = Σ_{i<j} a/d_ij + Σ_i b/d_ip          (d_ip: distance from robot i to the CoM beacon).

A robot that slides in contact moves only along the payload, so a slide that has settled sits at a local minimum of U
over the robot centres on the *contact curve* (the outline grown by the robot radius plus the slide gap). This
module finds such minima from many random starts (scipy's L-BFGS-B on the arc-length coordinates, with the exact
gradient) and reports their CoM error. It tells what a choice of b/a can achieve once the dispersion has settled,
independently of the controller's speeds, timers and start, and hence whether a CoM-error criterion for the paper's
method is within reach. (Only the ratio b/a matters: U scales with a.) It is a numerical search, not a proof: a
minimum whose basin is very small can be missed. So where no settled state meets the criterion, it also looks for
the configuration within the criterion nearest to force balance, and tests whether that configuration is stable.

Command line: ``swarm-equilibria [--presets ...] [--robots ...] [--ratios ...] [--starts N] [--out file.md]
[--plot file.png]``.
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import minimize

from swarm_agent.controller import DISPERSIONS, Params
from swarm_core import footbot, support
from swarm_core.payload import PRESETS, Payload, preset
from swarm_core.usage import UsageError

from . import execution

OVERLAP_STIFFNESS = 1e4      # penalty on overlapping robots (discs cannot overlap) [energy units / m²]


class ContactCurve:
    """Robot-centre positions on the grown outline, parameterised by arc length: a periodic cubic spline through
    points every ``spacing`` m, so that positions and tangents are smooth (the optimiser needs a smooth U)."""

    def __init__(self, payload: Payload, gap: float | None = None, spacing: float = 0.005):
        gap = Params().slide_gap if gap is None else gap      # the rim-to-payload gap the sliding robots keep
        ring = payload.polygon.buffer(footbot.RADIUS + gap, quad_segs=32).exterior
        self.length = float(ring.length)
        n = max(16, int(self.length / spacing))
        s = np.linspace(0.0, self.length, n + 1)
        xy = np.array([[p.x, p.y] for p in (ring.interpolate(v) for v in s[:-1])])
        self._spline = CubicSpline(s, np.vstack([xy, xy[:1]]), bc_type="periodic")
        self._tangent = self._spline.derivative()
        self.com = np.asarray(payload.com, float)

    def points(self, s: np.ndarray) -> np.ndarray:
        return self._spline(np.mod(s, self.length))

    def tangents(self, s: np.ndarray) -> np.ndarray:
        """d(point)/ds (unit length up to the spline's error)."""
        return self._tangent(np.mod(s, self.length))


def potential_and_forces(points: np.ndarray, com, a: float, b: float) -> tuple[float, np.ndarray]:
    """U at robot centres ``points`` (n x 2) and the force -∇U on each robot (n x 2): Eq. 1, plus the contact
    penalty that keeps discs from overlapping."""
    p = np.asarray(points, float)
    diff = p[:, None, :] - p[None, :, :]                     # p_i - p_j
    d = np.sqrt((diff ** 2).sum(-1))
    np.fill_diagonal(d, np.inf)
    d = np.maximum(d, 1e-9)
    u = 0.5 * a * np.sum(1.0 / d)
    force = (a / d ** 3)[..., None] * diff                    # a/d² along v̂_ji (from j to i)
    overlap = np.clip(2 * footbot.RADIUS - d, 0.0, None)
    u += 0.5 * OVERLAP_STIFFNESS * np.sum(overlap ** 2)
    force += (2 * OVERLAP_STIFFNESS * overlap / d)[..., None] * diff
    f = force.sum(axis=1)
    if b:
        rp = p - np.asarray(com, float)
        dp = np.linalg.norm(rp, axis=1)
        u += b * np.sum(1.0 / dp)
        f += (b / dp ** 3)[:, None] * rp                      # b/d_ip² along v̂_pi (away from the beacon)
    return float(u), f


def _energy(s, curve: ContactCurve, a: float, b: float):
    u, f = potential_and_forces(curve.points(s), curve.com, a, b)
    return u, -np.sum(f * curve.tangents(s), axis=1)


@dataclass(frozen=True)
class Settled:
    energy: float
    com_error: float           # [m]
    points: np.ndarray         # robot centres (n x 2)


def settle(curve: ContactCurve, s0, a: float = 1.0, b: float = 0.0) -> Settled:
    """The local minimum of U reached from arc-length coordinates ``s0`` (one per robot)."""
    res = minimize(_energy, np.asarray(s0, float), args=(curve, a, b), jac=True, method="L-BFGS-B",
                   options={"maxiter": 10000, "ftol": 1e-15, "gtol": 1e-10})
    pts = curve.points(res.x)
    return Settled(float(res.fun), float(support.com_error(pts, curve.com)), pts)


def settled_states(curve: ContactCurve, n: int, b_over_a: float, starts: int, rng) -> list[Settled]:
    """The settled state reached from each of ``starts`` uniformly random configurations of ``n`` robots."""
    return [settle(curve, np.sort(rng.uniform(0.0, curve.length, n)), 1.0, b_over_a) for _ in range(starts)]


def default_b_over_a() -> float:
    """b/a of the slide dispersion's default parameters (controller.Params with DISPERSIONS['slide'])."""
    p = Params.from_dict({**DISPERSIONS["slide"].params, "dispersion": "slide"})
    return p.b / p.a


def best_settled_error(payload: Payload, n: int, b_over_a: float, starts: int = 100, seed: int = 0) -> float:
    """The smallest CoM error [m] of the states Eq. 1 settles in from ``starts`` random starts: what the paper's
    dispersion can achieve at best on this payload with ``n`` robots."""
    curve = ContactCurve(payload)
    return min(x.com_error for x in settled_states(curve, n, b_over_a, starts, np.random.default_rng(seed)))


@dataclass(frozen=True)
class Balance:
    force: float               # the largest tangential force on any robot there
    com_error: float           # [m]
    stable: bool               # a small perturbation settles back within the bound


def closest_to_balance(curve: ContactCurve, n: int, b_over_a: float, bound: float, starts: int, rng,
                       kick: float = 0.002) -> Balance | None:
    """Among configurations whose CoM error is at most ``bound``, the one nearest to force balance: SLSQP on the
    sum of squared tangential forces under the error constraint, from ``starts`` random starts. ``stable`` tells
    whether it is a settled state a dispersion can stay in: shifting every robot by up to ``kick`` m along the
    payload and letting U settle again ends within ``bound``. A dispersion that stops at a small force (the
    controller's ``force_deadband``) can end in the ``bound`` region only near such a configuration."""
    def forces(s):
        return _energy(s, curve, 1.0, b_over_a)[1]

    def slack(s):        # bound² - error², smooth where the error is 0 (unlike the error itself)
        e = support.support_centroid(curve.points(s)) - curve.com
        return bound * bound - float(e @ e)

    best = None
    for _ in range(starts):
        res = minimize(lambda s: float(np.sum(forces(s) ** 2)), np.sort(rng.uniform(0.0, curve.length, n)),
                       method="SLSQP", constraints=[{"type": "ineq", "fun": slack}],
                       options={"maxiter": 500, "ftol": 1e-14})
        if slack(res.x) < -1e-9:
            continue
        f = float(np.abs(forces(res.x)).max())
        if best is None or f < best[0]:
            best = (f, res.x)
    if best is None:
        return None
    f, s = best
    err = float(support.com_error(curve.points(s), curve.com))
    after = settle(curve, s + rng.uniform(-kick, kick, n), 1.0, b_over_a)
    return Balance(f, err, bool(after.com_error <= bound))


def header(starts: int, threshold: float, seed: int) -> list[str]:
    lim = f"{threshold * 100:g} cm"
    return [f"Settled states of Eq. 1 on the contact curve: {starts} random starts per row, seed {seed} (each row "
            "its own random stream from it). CoM error in cm. Where no settled state is within the threshold, the last "
            f"two columns give the configuration within {lim} nearest to force balance that the search found (its "
            "largest tangential force on a robot, in the units of Eq. 1 with a = 1; the controller stops a robot below "
            f"`force_deadband` = {Params().force_deadband:g}), and whether it is stable (a 2 mm nudge settles back "
            f"within {lim}).", "",
            f"| payload | robots | b/a | lowest-energy state | best state | worst state | "
            f"starts settling ≤ {lim} | nearest to balance found within {lim}: largest force | stable |",
            "|---|---|---|---|---|---|---|---|---|"]


def row(job) -> str:
    """One row of the table: (preset, robots, b/a, starts, threshold, the row's seed sequence); one Dask task."""
    name, n, ratio, starts, threshold, seeds = job
    rng = np.random.default_rng(seeds)
    curve = ContactCurve(preset(name))
    states = settled_states(curve, n, ratio, starts, rng)
    err = np.array([x.com_error for x in states])
    low = err[int(np.argmin([x.energy for x in states]))]
    bal = "- | -"
    if err.min() > threshold:
        b = closest_to_balance(curve, n, ratio, threshold, max(10, starts // 2), rng)
        bal = "none found | -" if b is None else \
            f"{b.force:.3f} (at {b.com_error * 100:.2f} cm) | {'yes' if b.stable else 'no'}"
    return (f"| {name} | {n} | {ratio:g} | {low * 100:.2f} | {err.min() * 100:.2f} | "
            f"{err.max() * 100:.2f} | {np.mean(err <= threshold):.0%} | {bal} |")


def table(presets, robots, ratios, starts: int, threshold: float, seed: int, scheduler: str = "local") -> list[str]:
    """The table's lines; its rows as Dask tasks (swarm_studies.execution), each with a random stream of its own
    (the seed and the row's index), so that the table does not depend on where or in what order rows ran."""
    jobs = [(name, n, ratio, starts, threshold, [seed, k]) for k, (name, n, ratio) in
            enumerate((name, n, ratio) for name in presets for n in robots for ratio in ratios)]
    rows, _ = execution.run(row, jobs, scheduler, "equilibria", label=lambda j: f"{j[0]} {j[1]} b/a {j[2]:g}",
                            unit="row")
    return header(starts, threshold, seed) + rows


def plot(path, presets, robots, b_over_a: float, starts: int, seed: int) -> None:
    """One panel per preset (rows) and swarm size (columns): the best settled state, robots as discs."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle
    rng = np.random.default_rng(seed)
    fig, axes = plt.subplots(len(presets), len(robots), figsize=(3 * len(robots), 3 * len(presets)), squeeze=False)
    for i, name in enumerate(presets):
        payload = preset(name)
        curve = ContactCurve(payload)
        for j, n in enumerate(robots):
            ax = axes[i][j]
            best = min(settled_states(curve, n, b_over_a, starts, rng), key=lambda x: x.com_error)
            ring = np.vstack([payload.vertices, payload.vertices[:1]])
            ax.fill(*ring.T, color="0.85", ec="0.4", lw=1)
            for x, y in best.points:
                ax.add_patch(Circle((x, y), footbot.RADIUS, color="tab:blue", alpha=0.8))
            c = support.support_centroid(best.points)
            ax.plot(*payload.com, "x", color="tab:red", ms=9, mew=2)
            ax.plot(*c, "+", color="tab:green", ms=11, mew=2)
            ax.set_title(f"{name}, {n} robots: {best.com_error * 100:.2f} cm", fontsize=9)
            ax.set_aspect("equal")
            ax.axis("off")
            lim = payload.size / 2 + 2.5 * footbot.RADIUS
            ax.set_xlim(-lim, lim)
            ax.set_ylim(-lim, lim)
    fig.suptitle(f"Best settled state of Eq. 1 (b/a = {b_over_a:g}, {starts} random starts); "
                 "CoM x, support centroid +", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="swarm-equilibria", description="The settled states of the paper's "
                                 "dispersion (Eq. 1) on the payload presets, and their CoM error.")
    ap.add_argument("--presets", nargs="+", default=list(PRESETS), choices=tuple(PRESETS))
    ap.add_argument("--robots", nargs="+", type=int, default=[3, 5, 10])
    ap.add_argument("--ratios", nargs="+", type=float, default=[0.0, 0.1, 0.5, 2.0], help="values of b/a (>= 0)")
    ap.add_argument("--starts", type=int, default=100, help="random starts per row")
    ap.add_argument("--threshold", type=float, default=0.03, help="CoM error counted as a success [m]")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", help="also write the table to this Markdown file")
    ap.add_argument("--plot", help="also draw the best settled state of each case (at the agents' default b/a) "
                    "to this image file")
    execution.add_argument(ap)
    args = ap.parse_args(argv)
    if any(n < 2 for n in args.robots) or args.starts < 1 or any(r < 0 for r in args.ratios):
        ap.error("--robots must be >= 2, --starts >= 1 and --ratios >= 0")
    scheduler = execution.scheduler_of(args, ap)
    try:
        lines = table(args.presets, args.robots, args.ratios, args.starts, args.threshold, args.seed, scheduler)
    except UsageError as exc:
        print(f"swarm-equilibria: error: {exc}", file=sys.stderr)
        return 2
    print("\n".join(lines), flush=True)
    if args.out:
        with open(args.out, "w", encoding="utf-8") as f:
            f.write("# Where the slide dispersion can settle (generated by swarm-equilibria)\n\n"
                    "About `dispersion: slide` only (Eq. 1 projected on the payload's tangent); the paper's step "
                    "reading is measured by runs, in acceptance.md.\n\n"
                    + "\n".join(lines) + "\n\nCommand: `swarm-equilibria " + " ".join(argv or sys.argv[1:]) + "`\n")
    if args.plot:
        plot(args.plot, args.presets, args.robots, default_b_over_a(), args.starts, args.seed)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
