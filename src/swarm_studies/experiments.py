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
import functools
import itertools
import math
import statistics
import sys
from pathlib import Path
from typing import NamedTuple

from swarm_agent import methods
from swarm_agent.controller import DISPERSIONS
from swarm_bags.bag import BagError, load_run, summary
from swarm_core.payload import PRESETS, preset
from swarm_core.usage import UsageError

from . import equilibria, execution
from .sweep import GraphRun, probe, reusable, run_graph

METHODS = methods.NAMES
SHAPES = tuple(PRESETS)
SIZES = (3, 5, 10)
DISPERSION_NAMES = tuple(DISPERSIONS)
PLACEMENT_NAMES = ("cluster", "near", "around")
DEFAULT_PLACEMENTS = ("cluster", "around")      # potential's by default: the hard case and the paper's Fig. 2
EQ_STARTS = 100      # random starts per case for the acceptance table's settled-state bound
QUICK = dict(methods=METHODS, shapes=("circle", "cross"), sizes=(3, 10), seeds=1)
COLUMNS = ["method", "dispersion", "placement", "shape", "robots", "seed", "time_to_viable_s",
           "viable_after_dispersion_s", "com_error_30s_m", "final_com_error_m", "time_to_1cm_s", "settled_1cm_s",
           "live_time_to_viable_s", "live_com_error_30s_m", "final_live_com_error_m", "live_settled_1cm_s",
           "load_share_spread", "payload_drift_m", "final_viable", "failed_robots", "real_time_factor", "bag"]
# what the same seeds must reproduce whatever the scheduler and the machine: all but the wall clock's and the path
DETERMINISTIC = [c for c in COLUMNS if c not in ("real_time_factor", "bag")]
# summary.md's columns: (row key, heading, scale)
TABLE = [("time_to_viable_s", "time to viable [s]", 1),
         ("viable_after_dispersion_s", "viable after dispersion starts [s]", 1),
         ("com_error_30s_m", "CoM error at 30 s [cm]", 100),
         ("final_com_error_m", "final CoM error [cm]", 100),
         ("settled_1cm_s", "within 1 cm from [s]", 1), ("load_share_spread", "load-share spread", 1),
         ("payload_drift_m", "payload drift [mm]", 1000),
         ("live_time_to_viable_s", "time to viable, paper's metric [s]", 1),
         ("live_com_error_30s_m", "CoM error at 30 s, paper's metric [cm]", 100),
         ("final_live_com_error_m", "final CoM error, paper's metric [cm]", 100)]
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
        ps = list(placements) if placements else (list(DEFAULT_PLACEMENTS) if m == "potential" else ["cluster"])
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


def graph_run(c: Case, bags: Path, duration: float, log_dir: Path, probe_file: str) -> GraphRun:
    """The case as a task of the study (swarm_studies.sweep): the launcher's arguments and the row from its bag."""
    args = ["--method", c.method, "--shape", c.shape, "--robots", str(c.robots), "--seed", str(c.seed),
            "--placement", c.placement] + (["--dispersion", c.dispersion] if c.dispersion != NO_DISPERSION else [])
    return GraphRun(args, str(bags / f"{run_name(c)}.mcap"), str(log_dir), probe_file, duration,
                    functools.partial(row_from_bag, c))


def offline_row(c: Case, duration: float, params: dict | None = None) -> dict:
    """The run's row from the pure closed loop (swarm_studies.offline: the same World and Controllers, the same
    lockstep ticks, no DDS), every metric from the implementations the bag summary uses; ``params`` overrides the
    agents' parameters (the step study)."""
    from . import offline
    d = dict(params or {}, **({"dispersion": c.dispersion} if c.dispersion != NO_DISPERSION else {}))
    payload = preset(c.shape)
    goals = offline.plan_goals(payload, c.robots, c.placement, c.seed) if methods.get(c.method).needs_plan else None
    s = offline.summary(offline.run(payload, c.robots, duration, placement=c.placement, seed=c.seed,
                                    method=c.method, params=d, goals=goals))
    row = {k: s.get(k) for k in COLUMNS if k in s}
    row.update(c._asdict(), bag="", failed_robots=" ".join(s["failed_robots"]))
    return row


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
             "Every figure is computed from the run's bag by `swarm-replay --summary` (or, for a `--offline` sweep, "
             "from the pure closed loop by the same functions). Runs: 60 s; times from the experiment's start unless "
             "the column says otherwise. Two metrics: the robots carrying (this project's; unmarked columns) and the "
             "paper's (every live robot, touching or not). Placement `cluster`: side by side beside the payload; "
             "`near`: scattered 0.2-0.5 m round it; `around` (the paper's Fig. 2): one robot per sector, 0.2-0.5 m "
             "out.", "",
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


PAPER_VIABLE_S = 10.0    # the paper: viable within 10 s
PAPER_COM_CM = 3.0       # the paper: within a few cm (we take 3) by 30 s
HELD_OUT = range(3, 11)  # the seeds the step's constants were not tuned on (scripts/step_study.py)
CLAIM_CASES = ("circle", "square")   # the payloads of the paper's claims
# what limits each payload under Eq. 1 (the measurements behind acceptance.md; docs/controller.md)
LIMITS = {
    "circle": "nothing, from the all-round start: every reading meets the claims in every seed with the paper's "
              "metric (the step's robots are off the payload mid-step, so with the carriers' metric it meets them "
              "in 0-3 of 11); from the cluster the approach alone takes longer than 10 s.",
    "square": "with 3 and 5 robots Eq. 1's resting states: the slide and the continuous reading settle 17 and 6.4 cm "
              "off (the best settled states, last column: 18.8 and 7.7); the step, which leaves the contact curve "
              "and comes back, gets to a median 3.4 cm with 3 robots (4 of 11 seeds within 3 cm at 30 s) and 5.2 cm "
              "with 5 (none); 10 robots meet the claims with every reading.",
    "cross": "with 3 and 5 robots the same resting states (the slide 7.7 and 3.6 cm; the step does not find better "
             "ones off the arms' tips: 5.1 and 9.4 cm); 10 robots meet the claims in 10-11 of 11 seeds.",
    "peanut": "3 robots rest 4.4 cm off under Eq. 1 (the lobes; the step ends worse, 10 cm); 5 settle at 2.7 cm, "
              "just inside 3 cm; 10 meet the claims with every reading.",
}


def claims_met(r, live: bool) -> bool:
    """The paper's two claims for one run: viable within 10 s of the start, within 3 cm at 30 s; with the paper's
    metric (``live``: every live robot) or the carriers'."""
    k = "live_" if live else ""
    tv, e30 = r.get(f"{k}time_to_viable_s"), r.get(f"{k}com_error_30s_m")
    return tv is not None and tv <= PAPER_VIABLE_S and e30 is not None and e30 * 100 <= PAPER_COM_CM


def ours_met(r) -> bool:
    """This project's criteria for ``potential``: viable within 10 s after dispersion starts, final error of the
    robots carrying within 3 cm."""
    ta, ef = r.get("viable_after_dispersion_s"), r.get("final_com_error_m")
    return ta is not None and ta <= 10.0 and ef is not None and ef * 100 <= 3.0


def _cm(values) -> str:
    """median [max] in cm of the defined values; "no support" counts the undefined ones."""
    vals = [v * 100 for v in values if v is not None]
    miss = len(values) - len(vals)
    if not vals:
        return "no support"
    out = f"{statistics.median(vals):.2f} [{max(vals):.2f}]"
    return out + (f" ({miss} no support)" if miss else "")


def _worst_s(values) -> str:
    return "never" if any(v is None for v in values) or not values else f"{max(values):.1f}"


def write_acceptance(rows, path: Path, seeds: int):
    """The paper's claims, with the paper's metric (every live robot) and with the carriers', and this project's
    criteria, seed by seed, per payload x robots x dispersion x placement of ``potential``; the held-out count of
    the claims' payloads; ``potential-refine``'s 5 mm. The settled-state bound is the slide's (swarm-equilibria)."""
    source = "the real graph (one bag per run)" if any(r.get("bag") for r in rows) else \
        "the pure closed loop (`swarm-experiments --offline`: the same World and Controllers ticking in lockstep " \
        "as on the graph, no DDS)"
    lines = [f"# Acceptance of the potential methods (generated by swarm-experiments; seeds 0-{seeds - 1})", "",
             "Regenerate: `swarm-experiments --offline --methods potential potential-refine --placements cluster near "
             f"around --seeds {seeds} --jobs 2` ({len(rows)} runs here; the full table: 1584 runs, 16 minutes on 2 cores).",
             "",
             f"60 s runs on {source}. **The paper's claims**: viable within {PAPER_VIABLE_S:g} s of the experiment's "
             f"start and within a few cm ({PAPER_COM_CM:g} cm here) at 30 s, checked with **the paper's metric**: the "
             "support polygon formed by every live robot, touching the payload or not (in these fault-free runs: "
             "every robot). Beside it the same claims with **the carriers' metric** (only robots touching the "
             "payload, this project's criterion throughout), and **this project's criteria** for `potential`: viable "
             "within 10 s after dispersion starts, final error of the robots carrying ≤ 3 cm. Counts are seeds "
             "meeting them; CoM errors are median [worst] over the seeds. The last column is not a run: the "
             "smallest CoM error of the states the slide settles in on that payload, from "
             f"{EQ_STARTS} random starts (`swarm-equilibria`). From the `around` start (the paper's Fig. 2: one robot "
             "per sector) the robots surround the CoM from the first tick, so the paper's polygon holds it at 0 s; "
             "the claim that decides is the 30-s error.", "",
             "| payload | robots | dispersion | placement | claims, paper's metric | claims, carriers' metric | "
             "viable from start, worst [s] (paper's) | CoM error at 30 s [cm] (paper's) | CoM error at 30 s [cm] "
             "(carrying) | final CoM error [cm] (carrying) | this project's criteria | slide's best settled "
             "state [cm] |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    b_over_a = equilibria.default_b_over_a()
    met: dict = {}
    pot = sorted({variant(r) for r in rows if r["method"] == "potential"}, key=_variant_order)
    for s in SHAPES:
        for n in SIZES:
            bound = None
            for v in pot:
                grp = [r for r in rows if variant(r) == v and r["shape"] == s and int(r["robots"]) == n]
                if not grp:
                    continue
                paper = [claims_met(r, True) for r in grp]
                carriers = [claims_met(r, False) for r in grp]
                ours = [ours_met(r) for r in grp]
                held = [claims_met(r, True) for r in grp if int(r["seed"]) in HELD_OUT and s in CLAIM_CASES]
                m = met.setdefault(v[1:], [0, 0, 0, 0, 0, 0])
                for i, x in enumerate((sum(paper), sum(carriers), sum(ours), len(grp), sum(held), len(held))):
                    m[i] += x
                if bound is None:
                    bound = equilibria.best_settled_error(preset(s), n, b_over_a, EQ_STARTS) * 100
                k = len(grp)
                lines.append(
                    f"| {s} | {n} | {v[1]} | {v[2]} | {sum(paper)}/{k} | {sum(carriers)}/{k} | "
                    f"{_worst_s([r.get('live_time_to_viable_s') for r in grp])} | "
                    f"{_cm([r.get('live_com_error_30s_m') for r in grp])} | "
                    f"{_cm([r.get('com_error_30s_m') for r in grp])} | {_cm([r.get('final_com_error_m') for r in grp])} "
                    f"| {sum(ours)}/{k} | {bound:.2f} |")
    lines += ["", "| dispersion | placement | seed-cases meeting the paper's claims, paper's metric | the same, "
              "carriers' metric | this project's criteria | circle and square, held-out seeds 3-10: paper's claims, "
              "paper's metric |", "|---|---|---|---|---|---|"]
    lines += [f"| {d} | {p} | {a} of {k} | {b} of {k} | {c} of {k} | " + (f"{h} of {hk}" if hk else "-") + " |"
              for (d, p), (a, b, c, k, h, hk) in sorted(met.items(), key=lambda x: _variant_order(("potential",
                                                                                                     *x[0])))]
    lines += ["", "What limits each payload:", ""] + [f"- **{s}**: {LIMITS[s]}" for s in SHAPES if s in LIMITS]
    refine = [r for r in rows if r["method"] == "potential-refine"]
    if refine:
        lines += ["", "`potential-refine` (its default dispersion), final CoM error ≤ 5 mm (carrying):", "",
                  "| payload | robots | placement | seeds | final CoM error [cm] (carrying) |", "|---|---|---|---|---|"]
        for s in SHAPES:
            for n in SIZES:
                for p in PLACEMENT_NAMES:
                    grp = [r for r in refine if r["shape"] == s and int(r["robots"]) == n and r["placement"] == p]
                    if grp:
                        ok = sum(r["final_com_error_m"] is not None and r["final_com_error_m"] <= 0.005 for r in grp)
                        lines.append(f"| {s} | {n} | {p} | {ok}/{len(grp)} | "
                                     f"{_cm([r['final_com_error_m'] for r in grp])} |")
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


def _offline_case(job) -> dict:
    c, duration = job
    return offline_row(c, duration)


def write_rows(rows, path: Path) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in sorted(rows, key=lambda r: (_variant_order(variant(r)), SHAPES.index(r["shape"]), r["robots"],
                                             r["seed"])):
            w.writerow({k: r.get(k) for k in COLUMNS})


def read_rows(path: Path) -> list[dict]:
    """runs(-offline).csv back into rows (numbers as numbers, empty cells as None)."""
    text = {"method", "dispersion", "placement", "shape", "failed_robots", "bag"}
    rows = []
    for r in csv.DictReader(open(path, newline="")):
        row = {}
        for k, v in r.items():
            if k in text:
                row[k] = v
            elif k in ("robots", "seed"):
                row[k] = int(v)
            elif k == "final_viable":
                row[k] = v == "True"
            else:
                row[k] = float(v) if v not in ("", "None") else None
        rows.append(row)
    return rows


def sweep_offline(todo, duration: float, scheduler: str, out: Path, seeds: int, report_only: bool = False) -> int:
    """The sweep in the pure closed loop as Dask tasks (a few runs per task): runs-offline.csv, summary-offline.md
    (beside the graph's runs.csv and summary.md) and acceptance.md (no bags, so no figures)."""
    out.mkdir(parents=True, exist_ok=True)
    if report_only:                   # the tables again from the rows there are (e.g. after editing LIMITS)
        rows = read_rows(out / "runs-offline.csv")
        seeds = len({r["seed"] for r in rows})
    else:
        rows, _ = execution.run(_offline_case, [(c, duration) for c in todo], scheduler, "sweep (offline)",
                                label=lambda j: run_name(j[0]), chunk=4)
    write_rows(rows, out / "runs-offline.csv")
    write_table(rows, out / "summary-offline.md", seeds)
    write_acceptance(rows, out / "acceptance.md", seeds)
    print(f"{len(rows)} runs (pure closed loop); results in {out}/ (runs-offline.csv, summary-offline.md, "
          "acceptance.md)")
    return 0


def main(argv=None) -> int:
    try:
        return _main(argv)
    except UsageError as exc:            # e.g. no Dask scheduler at the address given: one line, exit 2
        print(f"swarm-experiments: error: {exc}", file=sys.stderr)
        return 2


def _main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="swarm-experiments", description=__doc__.split("\n\n")[0])
    ap.add_argument("--methods", nargs="+", choices=METHODS, default=list(METHODS))
    ap.add_argument("--shapes", nargs="+", choices=SHAPES, default=list(SHAPES))
    ap.add_argument("--sizes", nargs="+", type=int, default=list(SIZES))
    ap.add_argument("--dispersions", nargs="+", choices=DISPERSION_NAMES,
                    help="dispersions of the potential methods (default: both for potential, the default for "
                         "potential-refine)")
    ap.add_argument("--placements", nargs="+", choices=PLACEMENT_NAMES,
                    help="start placements (default: both for potential, cluster for the others)")
    ap.add_argument("--seeds", type=int, default=None, help="seeds 0..N-1 (default 3; the resilience study 1)")
    ap.add_argument("--duration", type=float, default=60.0, help="simulated seconds per run")
    ap.add_argument("--resilience", action="store_true",
                    help="the resilience study instead (swarm_studies.resilience): faults and malicious agents at 20 s, "
                         "10 robots, 120 s; default payloads peanut and cross, one seed")
    ap.add_argument("--transport", action="store_true",
                    help="the collective-transport study instead (swarm_studies.transport_study): every method's "
                         "distribution, then the same transport, against the baseline without distribution, on the "
                         "presets and a user's payload, 3 seeds, and faults during the transport (the pure loop)")
    ap.add_argument("--offline", action="store_true",
                    help="the pure closed loop (swarm_studies.offline: the same World and Controllers in lockstep, no "
                         "DDS, no bags) instead of the graph: the sweep's tables without figures; with "
                         "--resilience, the adaptation on and off on every payload")
    ap.add_argument("--scenarios", nargs="+", default=None,
                    help="with --resilience: only these scenarios (names as in the table, e.g. 'stop 3')")
    ap.add_argument("--report-only", action="store_true",
                    help="with --resilience: no runs; the tables and figures from the complete bags there are; with "
                         "--offline: the tables from the runs-offline.csv there is; with --transport: its table "
                         "from the transport.csv there is")
    ap.add_argument("--quick", action="store_true",
                    help="one seed, circle and cross, 3 and 10 robots, all methods (under 10 minutes here)")
    execution.add_argument(ap)
    ap.add_argument("--resume", action="store_true", help="skip runs whose bag already exists and is complete")
    ap.add_argument("--planner-study", action=argparse.BooleanOptionalAction, default=True,
                    help="after a graph sweep, also the paper's planner-only study (OddRuGS against exact on the "
                         "reference circle and box: planner-study.md and .png; about 15 s): on by default")
    ap.add_argument("--out", default=None, help="output folder (default docs/results, or docs/results/quick)")
    ap.add_argument("--bags", default=None, help="bag folder (default runs/experiments[-quick])")
    o = ap.parse_args(argv)
    scheduler = execution.scheduler_of(o, ap)
    if o.transport:
        from . import transport_study
        return transport_study.run(3 if o.seeds is None else o.seeds, scheduler, Path(o.out or "docs/results"),
                                   o.report_only)
    if o.resilience:
        from . import resilience
        if o.offline:
            return resilience.run_offline(o.methods, o.shapes, 1 if o.seeds is None else o.seeds, scheduler,
                                          Path(o.out or "docs/results"), o.report_only)
        shapes = o.shapes if o.shapes != list(SHAPES) else ["peanut", "cross"]
        return resilience.run(o.methods, shapes, 1 if o.seeds is None else o.seeds, scheduler,
                              Path(o.out or "docs/results"), Path(o.bags or "runs/resilience"), o.resume, o.scenarios,
                              o.report_only)
    o.seeds = 3 if o.seeds is None else o.seeds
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
    if o.offline:
        return sweep_offline(todo, o.duration, scheduler, out, o.seeds, o.report_only)
    rows, pending = [], []
    for t in todo:
        bag = bags / f"{run_name(t)}.mcap"
        if o.resume and reusable(bag):
            rows.append(row_from_bag(t, bag))          # a complete bag: reuse it
        else:
            pending.append(t)
    with probe(bags) as probe_file:
        new, errors = run_graph([graph_run(t, bags, o.duration, logs, probe_file) for t in pending], scheduler,
                                "sweep", len(rows), len(todo), label=lambda j: Path(j.bag).stem)
    rows += new
    write_rows(rows, out / "runs.csv")
    write_table(rows, out / "summary.md", o.seeds)
    write_acceptance(rows, out / "acceptance.md", o.seeds)
    figures(rows, out, o.shapes, o.sizes)
    if o.planner_study:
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
