"""``swarm-experiments``: the paper's results from recorded runs, with one command.

Sweeps variant (method, dispersion, placement) x payload x swarm size x seed, each run through the real launcher and
node graph and recorded to its own bag; by default ``potential`` runs with both dispersions from both placements
(the comparison of the paper's reading with the slide), the other methods with their defaults from the cluster;
every metric is then computed from the bags by :func:`swarm_bags.bag.summary` (never from memory).
Writes ``runs.csv`` (every run), ``summary.md`` (medians and min/max over seeds) and the figures into the output
folder (default ``docs/results``), plus the planner-only study of the paper beside the exact planner.
"""
from __future__ import annotations

import argparse
import csv
import itertools
import math
import os
import statistics
import sys
from pathlib import Path
from typing import NamedTuple

from swarm_agent import methods
from swarm_agent.controller import DISPERSIONS
from swarm_bags.bag import BagError, load_run, summary
from swarm_core.payload import PRESETS, preset

from . import equilibria
from .sweep import launch_run, reusable, run_cases

METHODS = methods.NAMES
SHAPES = tuple(PRESETS)
SIZES = (3, 5, 10)
DISPERSION_NAMES = tuple(DISPERSIONS)
PLACEMENT_NAMES = ("cluster", "near")
EQ_STARTS = 100      # random starts per case for the acceptance table's settled-state bound
QUICK = dict(methods=METHODS, shapes=("circle", "cross"), sizes=(3, 10), seeds=1)
COLUMNS = ["method", "dispersion", "placement", "shape", "robots", "seed", "time_to_viable_s",
           "viable_after_dispersion_s", "com_error_30s_m", "final_com_error_m", "time_to_1cm_s", "settled_1cm_s",
           "load_share_spread", "payload_drift_m", "final_viable", "failed_robots", "real_time_factor", "bag"]
# the deterministic columns: what the same seed must reproduce exactly
TABLE = [("time_to_viable_s", "time to viable [s]", 1),
         ("viable_after_dispersion_s", "viable after dispersion starts [s]", 1),
         ("com_error_30s_m", "CoM error at 30 s [cm]", 100),
         ("final_com_error_m", "final CoM error [cm]", 100),
         ("settled_1cm_s", "within 1 cm from [s]", 1), ("load_share_spread", "load-share spread", 1),
         ("payload_drift_m", "payload drift [mm]", 1000)]
NO_DISPERSION = "-"      # the planned methods' dispersion column


class Case(NamedTuple):
    method: str
    dispersion: str
    placement: str
    shape: str
    robots: int
    seed: int


def variants(names, dispersions=None, placements=None) -> list[tuple[str, str, str]]:
    """(method, dispersion, placement) to run. Defaults: ``potential`` with every dispersion from every placement;
    ``potential-refine`` with the default dispersion; both from the cluster unless asked; the planned methods (no
    dispersion) from the cluster. ``dispersions``/``placements`` given: every method that uses them gets them."""
    out = []
    for m in names:
        planned = methods.get(m).needs_plan
        if planned:
            ds = [NO_DISPERSION]
        elif dispersions:
            ds = list(dispersions)
        else:
            ds = list(DISPERSION_NAMES) if m == "potential" else [methods.get(m).params_with().dispersion]
        ps = list(placements) if placements else (list(PLACEMENT_NAMES) if m == "potential" else ["cluster"])
        out += [(m, d, p) for d in ds for p in ps]
    return out


def variant(r) -> tuple[str, str, str]:
    return r["method"], r["dispersion"], r["placement"]


def label(method, dispersion, placement) -> str:
    """A variant's name in file names and tables: the method, then what differs from its plain run."""
    parts = [method] + ([dispersion] if dispersion != NO_DISPERSION and method == "potential" else []) + \
        ([placement] if placement != "cluster" or method == "potential" else [])
    return "-".join(parts)


def run_name(c: Case) -> str:
    return f"{label(c.method, c.dispersion, c.placement)}-{c.shape}-n{c.robots}-s{c.seed}"


def one_run(c: Case, bags: Path, duration: float, domain: int, log_dir: Path) -> dict:
    bag = bags / f"{run_name(c)}.mcap"
    args = ["--method", c.method, "--shape", c.shape, "--robots", str(c.robots), "--seed", str(c.seed),
            "--placement", c.placement] + (["--dispersion", c.dispersion] if c.dispersion != NO_DISPERSION else [])
    launch_run(args, bag, domain, duration, log_dir)
    return row_from_bag(c, bag)


def row_from_bag(c: Case, bag: Path) -> dict:
    """The run's row, every metric from the bag; the variant as the bag records it (checked against ``c``)."""
    s = summary(bag)
    row = {k: s.get(k) for k in COLUMNS if k in s}
    recorded = (s.get("dispersion") or NO_DISPERSION, s.get("placement") or "cluster")
    if (recorded[0] if c.dispersion != NO_DISPERSION else NO_DISPERSION, recorded[1]) != (c.dispersion, c.placement):
        raise BagError(f"{bag}: recorded as dispersion {recorded[0]}, placement {recorded[1]}, not {c.dispersion}, "
                       f"{c.placement}")
    row.update(method=c.method, dispersion=c.dispersion, placement=c.placement, shape=c.shape, robots=c.robots,
               seed=c.seed, bag=str(bag), failed_robots=" ".join(s["failed_robots"]))
    return row


def _fmt(values, scale, word="never"):
    """median [min-max] of the defined values; ``word`` counts the undefined ones (never reached / no support)."""
    vals = [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    if not vals:
        return word
    med = statistics.median(vals) * scale
    missing = len(values) - len(vals)
    extra = f" ({missing} {word})" if missing else ""

    def g(x):
        return "0" if abs(x) < 5e-4 else f"{x:.3g}"
    if len(vals) == 1:
        return f"{g(med)}{extra}"
    return f"{g(med)} [{g(min(vals) * scale)}-{g(max(vals) * scale)}]{extra}"


def _variant_order(v):
    m, d, p = v
    return (METHODS.index(m), DISPERSION_NAMES.index(d) if d in DISPERSION_NAMES else -1,
            PLACEMENT_NAMES.index(p) if p in PLACEMENT_NAMES else len(PLACEMENT_NAMES))


def write_table(rows, path: Path, seeds: int):
    lines = [f"# Sweep summary (generated by swarm-experiments; median [min-max] over {seeds} seed(s))", "",
             "Every figure is computed from the run's bag by `swarm-replay --summary`. Runs: 60 s; times from the "
             "experiment's start unless the column says otherwise. Placement `cluster`: side by side beside the "
             "payload; `near` (the paper's set-up): scattered 0.2-0.5 m round it.", "",
             "| method | dispersion | placement | payload | robots | " + " | ".join(h for _, h, _ in TABLE) +
             " | viable at end |",
             "|---|---|---|---|---|" + "---|" * len(TABLE) + "---|"]
    key = lambda r: (_variant_order(variant(r)), SHAPES.index(r["shape"]), r["robots"])  # noqa: E731
    for (v, s, n), grp in itertools.groupby(sorted(rows, key=key), key=lambda r: (variant(r), r["shape"], r["robots"])):
        grp = list(grp)
        cells = ["n/a" if k == "viable_after_dispersion_s" and methods.get(v[0]).needs_plan else
                 _fmt([r[k] for r in grp], scale, "no support" if "com_error" in k else "never")
                 for k, _, scale in TABLE]
        viable = sum(1 for r in grp if r["final_viable"] in (True, "True"))
        lines.append(f"| {' | '.join(v)} | {s} | {n} | " + " | ".join(cells) + f" | {viable}/{len(grp)} |")
    lines += ["", "n/a: the planned methods have no dispersion phase. The real-time factor of each run, which "
                  "depends on the machine's load, is in runs.csv only, so that this file is the same for the same seeds."]
    path.write_text("\n".join(lines) + "\n")


def _worst(rows, case: dict, field):
    """The worst (largest) value of ``field`` over the seeds of one case (the rows whose fields equal ``case``),
    None if any seed never got there."""
    vals = [r[field] for r in rows if all(r[k] == x for k, x in case.items())]
    if not vals:
        return None, 0
    return (None if any(v is None for v in vals) else max(vals)), len(vals)


def _mark(v, limit, scale=1.0, missing="never"):
    return f"{missing} ✗" if v is None else f"{v * scale:.3g} {'✓' if v * scale <= limit else '✗'}"


PAPER_VIABLE_S = 10.0    # the paper: viable within 10 s
PAPER_COM_CM = 3.0       # the paper: within a few cm (we take 3) by 30 s


def write_acceptance(rows, path: Path, seeds: int):
    """The paper's claims and this project's criteria, case by case (worst seed): for ``potential``, per dispersion
    and placement, viable within 10 s of the experiment's start and within 3 cm at 30 s (the paper's claims) and
    viable within 10 s of dispersion starting and within 3 cm at the end (this project's); for
    ``potential-refine``, final ≤ 5 mm. The settled-state bound is the slide's (swarm-equilibria)."""
    lines = [f"# Acceptance of the potential methods (generated by swarm-experiments; worst of seeds 0-{seeds - 1})",
             "", "60 s runs on the real graph. The paper's claims: viable within 10 s of the experiment's start, "
             "within a few cm (3 cm here) by 30 s. This project's criteria: viable within 10 s after dispersion "
             "starts; final CoM error ≤ 3 cm (`potential`), ≤ 5 mm (`potential-refine`). The last column is not a "
             "run: it is the smallest CoM error of the states the slide dispersion (Eq. 1 projected on the payload's "
             f"tangent, the agents' default a and b) settles in on that payload, from {EQ_STARTS} random starts "
             "(`swarm-equilibria`); above 3 cm, no settled slide meets the `potential` criterion. It says nothing "
             "about the step dispersion.", "",
             "| payload | robots | dispersion | placement | viable from start [s] | CoM error at 30 s [cm] | "
             "paper's claims | viable after dispersion starts [s] | final CoM error [cm] | slide's best settled "
             "state [cm] |", "|---|---|---|---|---|---|---|---|---|---|"]
    b_over_a = equilibria.default_b_over_a()
    met: dict = {}
    passed = total = 0
    pot = sorted({variant(r) for r in rows if r["method"] == "potential"}, key=_variant_order)
    for s in SHAPES:
        for n in SIZES:
            bound = None
            for v in pot:
                key = dict(zip(("method", "dispersion", "placement"), v), shape=s, robots=n)
                tv, k = _worst(rows, key, "time_to_viable_s")
                if not k:
                    continue
                e30, _ = _worst(rows, key, "com_error_30s_m")
                ta, _ = _worst(rows, key, "viable_after_dispersion_s")
                ef, _ = _worst(rows, key, "final_com_error_m")
                paper = tv is not None and tv <= PAPER_VIABLE_S and e30 is not None and e30 * 100 <= PAPER_COM_CM
                met.setdefault(v[1:], [0, 0])
                met[v[1:]][0] += paper
                met[v[1:]][1] += 1
                ours = [_mark(ta, 10.0), _mark(ef, 3.0, 100, "no support")]
                passed += sum(c.endswith("✓") for c in ours)
                total += 2
                if bound is None:
                    bound = equilibria.best_settled_error(preset(s), n, b_over_a, EQ_STARTS) * 100
                lines.append(f"| {s} | {n} | {v[1]} | {v[2]} | {_mark(tv, PAPER_VIABLE_S)} | "
                             f"{_mark(e30, PAPER_COM_CM, 100, 'no support')} | {'✓' if paper else '✗'} | " + " | ".join(ours) +
                             f" | {bound:.2f} |")
    lines += ["", "| dispersion | placement | cases meeting the paper's claims |", "|---|---|---|"]
    lines += [f"| {d} | {p} | {a} of {b} |" for (d, p), (a, b) in sorted(met.items())]
    refine = [("potential-refine", s, n) for s in SHAPES for n in SIZES]
    cells = []
    for m, s, n in refine:
        e, k = _worst(rows, dict(method=m, shape=s, robots=n), "final_com_error_m")
        if k:
            cells.append(f"| {s} | {n} | {_mark(e, 0.5, 100)} |")
            passed += cells[-1].endswith("✓ |")
            total += 1
    if cells:
        lines += ["", "`potential-refine` (cluster start, its default dispersion):", "",
                  "| payload | robots | final CoM error [cm] |", "|---|---|---|"] + cells
    lines += ["", f"This project's criteria: {passed} of {total} met."]
    path.write_text("\n".join(lines) + "\n")


def figures(rows, out: Path, shapes, sizes):
    """Per variant: the final configurations and the CoM error over time of seed 0."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from swarm_view.figures import draw_configuration, plot_error
    seed0 = {(variant(r), r["shape"], r["robots"]): r for r in rows if int(r["seed"]) == 0}
    colors = dict(zip(sizes, ("tab:blue", "tab:orange", "tab:green", "tab:red")))
    for v in sorted({variant(r) for r in rows}, key=_variant_order):
        name = label(*v)
        fig, axes = plt.subplots(len(shapes), len(sizes), figsize=(3.2 * len(sizes), 3.2 * len(shapes)),
                                 squeeze=False)
        fig2, axes2 = plt.subplots(1, len(shapes), figsize=(4 * len(shapes), 3.4), squeeze=False)
        for i, s in enumerate(shapes):
            for j, n in enumerate(sizes):
                r = seed0.get((v, s, n))
                ax = axes[i][j]
                if r is None:
                    ax.axis("off")
                    continue
                d = load_run(r["bag"])
                draw_configuration(ax, d, d.final, title=f"{s}, {n} robots: {d.final.com_error * 100:.2f} cm")
                ax.title.set_fontsize(9)
                ax.tick_params(labelsize=7)
                plot_error(axes2[0][i], d, label=f"{n} robots", color=colors.get(n))
            axes2[0][i].set_title(s)
            axes2[0][i].legend(fontsize=7)
        fig.suptitle(f"final configurations, {name} (seed 0)")
        fig.tight_layout()
        fig.savefig(out / f"configurations-{name}.png", dpi=90)
        fig2.suptitle(f"CoM error over time, {name} (seed 0)")
        fig2.tight_layout()
        fig2.savefig(out / f"com-error-{name}.png", dpi=90)
        plt.close(fig)
        plt.close(fig2)


def planner_study(out: Path, seeds: int):
    """The paper's planner-only study (OddRuGS on circle and box, 3/5/10 robots, cost over steps) beside exact."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from oddrugs_planner import reference
    from oddrugs_planner.plan import plan
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    lines = ["| payload | robots | OddRuGS best / median / worst | exact (proven) |", "|---|---|---|---|"]
    for ax, shape in zip(axes, ("circle", "box")):
        v = reference.points(shape)
        for n, c in zip((3, 5, 10), ("tab:blue", "tab:orange", "tab:green")):
            runs = [plan(v, (0, 0), n, "oddrugs", seed=s, grasp="vertices") for s in range(seeds)]
            h = np.array([r.cost_history + [r.cost_history[-1]] * (1001 - len(r.cost_history)) for r in runs])
            best_so_far = np.minimum.accumulate(h, axis=1)
            ax.plot(np.median(h, axis=0), color=c, lw=0.6, alpha=0.5)
            ax.plot(np.median(best_so_far, axis=0), color=c, lw=1.8, label=f"{n} robots: OddRuGS best so far")
            ex = plan(v, (0, 0), n, "exact", grasp="vertices")
            ax.axhline(max(ex.cost, 1e-4), color=c, ls="--", lw=1, label=f"{n} robots: exact optimum {ex.cost:.4f}")
            costs = [r.cost for r in runs]
            lines.append(f"| {shape} | {n} | {min(costs):.4f} / {statistics.median(costs):.4f} / {max(costs):.4f} "
                         f"| {ex.cost:.5f} (gap {ex.gap:.2g}) |")
        ax.set_yscale("log")
        ax.set_title(f"{shape} (reference discretization, radius 4): median over {seeds} seeds")
        ax.set_xlabel("step")
        ax.set_ylabel("CoM error (reference units)")
        ax.legend(fontsize=6)
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "planner-study.png", dpi=90)
    plt.close(fig)
    (out / "planner-study.md").write_text(
        f"# Planner-only study (generated; OddRuGS 1000 steps, stay 0.2, {seeds} seeds)\n\n" + "\n".join(lines) + "\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="swarm-experiments", description=__doc__.split("\n\n")[0])
    ap.add_argument("--methods", nargs="+", choices=METHODS, default=list(METHODS))
    ap.add_argument("--shapes", nargs="+", choices=SHAPES, default=list(SHAPES))
    ap.add_argument("--sizes", nargs="+", type=int, default=list(SIZES))
    ap.add_argument("--dispersions", nargs="+", choices=DISPERSION_NAMES,
                    help="dispersions of the potential methods (default: both for potential, the default for "
                         "potential-refine)")
    ap.add_argument("--placements", nargs="+", choices=PLACEMENT_NAMES,
                    help="start placements (default: both for potential, cluster for the others)")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--duration", type=float, default=60.0, help="simulated seconds per run")
    ap.add_argument("--resilience", action="store_true",
                    help="the resilience study instead (swarm_studies.resilience): faults and malicious agents at 20 s, "
                         "10 robots, 120 s; default payloads peanut and cross, one seed")
    ap.add_argument("--offline", action="store_true",
                    help="with --resilience: the adaptation on and off on every payload, in the pure closed loop "
                         "(swarm_studies.offline), not the graph")
    ap.add_argument("--scenarios", nargs="+", default=None,
                    help="with --resilience: only these scenarios (names as in the table, e.g. 'stop 3')")
    ap.add_argument("--report-only", action="store_true",
                    help="with --resilience: no runs; the tables and figures from the complete bags there are")
    ap.add_argument("--quick", action="store_true",
                    help="one seed, circle and cross, 3 and 10 robots, all methods (under 10 minutes here)")
    ap.add_argument("--jobs", type=int, default=1, help="runs side by side, each on its own ROS domain")
    ap.add_argument("--resume", action="store_true", help="skip runs whose bag already exists and is complete")
    ap.add_argument("--out", default=None, help="output folder (default docs/results, or docs/results/quick)")
    ap.add_argument("--bags", default=None, help="bag folder (default runs/experiments[-quick])")
    o = ap.parse_args(argv)
    if o.resilience:
        from . import resilience
        if o.offline:
            return resilience.run_offline(o.methods, o.shapes, 1 if o.seeds == 3 else o.seeds, o.jobs,
                                          Path(o.out or "docs/results"))
        shapes = o.shapes if o.shapes != list(SHAPES) else ["peanut", "cross"]
        return resilience.run(o.methods, shapes, 1 if o.seeds == 3 else o.seeds, o.jobs, Path(o.out or "docs/results"),
                              Path(o.bags or "runs/resilience"), o.resume, o.scenarios, o.report_only)
    if o.quick:
        o.methods, o.shapes, o.sizes, o.seeds = list(QUICK["methods"]), list(QUICK["shapes"]), list(QUICK["sizes"]), 1
    out = Path(o.out or ("docs/results/quick" if o.quick else "docs/results"))
    bags = Path(o.bags or ("runs/experiments-quick" if o.quick else "runs/experiments"))
    out.mkdir(parents=True, exist_ok=True)
    bags.mkdir(parents=True, exist_ok=True)
    logs = bags / "logs"
    logs.mkdir(exist_ok=True)
    todo = [Case(*v, s, n, seed) for v in variants(o.methods, o.dispersions, o.placements) for s in o.shapes
            for n in o.sizes for seed in range(o.seeds)]
    rows, pending = [], []
    for t in todo:
        bag = bags / f"{run_name(t)}.mcap"
        if o.resume and reusable(bag):
            rows.append(row_from_bag(t, bag))          # a complete bag: reuse it
        else:
            pending.append(t)
    new, errors = run_cases(pending, lambda t, domain: one_run(t, bags, o.duration, domain, logs), o.jobs, len(rows),
                            len(todo), "sweep", 20 + os.getpid() % 30, run_name)
    rows += new
    with open(out / "runs.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in sorted(rows, key=lambda r: (_variant_order(variant(r)), SHAPES.index(r["shape"]), r["robots"],
                                             r["seed"])):
            w.writerow({k: r.get(k) for k in COLUMNS})
    write_table(rows, out / "summary.md", o.seeds)
    write_acceptance(rows, out / "acceptance.md", o.seeds)
    figures(rows, out, o.shapes, o.sizes)
    planner_study(out, seeds=5 if o.quick else 20)
    rtf = [r["real_time_factor"] for r in rows if r.get("real_time_factor")]
    if rtf:
        print(f"real-time factor: median {statistics.median(rtf):.1f}x over {len(rtf)} runs")
    print(f"{len(rows)} runs; results in {out}/ (runs.csv, summary.md, acceptance.md, figures); bags in {bags}/")
    if errors:
        print(f"{len(errors)} run(s) failed: see the logs in {logs}/")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
