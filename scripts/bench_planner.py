#!/usr/bin/env python3
"""Planner benchmark (a script, not a test): OddRuGS over 20 seeds against the exact planner, on the reference
code's discretization (a circle of 128 vertices, radius 4; a box of 124 boundary points), n = 3, 5, 10, 20.

Prints a Markdown table (best / median / worst OddRuGS cost, first supported step, time; exact cost, gap, time) and,
with --json FILE, the raw figures (the experiments use them for the planner study figure).
Usage: scripts/bench_planner.py [--seeds 20] [--steps 1000] [--stay 0.2] [--centroid points] [--json out.json]
"""
from __future__ import annotations

import argparse
import json
import statistics
import time

from oddrugs_planner import reference
from oddrugs_planner.plan import plan


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--stay", type=float, default=0.2)
    ap.add_argument("--centroid", default="points", choices=("points", "hull"))
    ap.add_argument("--sizes", type=int, nargs="+", default=[3, 5, 10, 20])
    ap.add_argument("--json", metavar="FILE")
    o = ap.parse_args()
    rows, raw = [], {}
    for shape in ("circle", "box"):
        v = reference.points(shape)
        for n in o.sizes:
            runs = [plan(v, (0, 0), n, "oddrugs", max_steps=o.steps, stay_probability=o.stay, seed=s,
                         centroid=o.centroid) for s in range(o.seeds)]
            costs = [r.cost for r in runs]
            firsts = [r.first_supported_step for r in runs if r.first_supported_step >= 0]
            times = [r.solve_time_s for r in runs]
            t0 = time.perf_counter()
            ex = plan(v, (0, 0), n, "exact", centroid=o.centroid)
            ex_time = time.perf_counter() - t0
            assert ex.success, ex.message
            rows.append((shape, n, min(costs), statistics.median(costs), max(costs),
                         statistics.median(firsts) if firsts else None, len(firsts), statistics.median(times),
                         ex.cost, ex.gap, ex_time, ex.message))
            raw[f"{shape}-{n}"] = {"oddrugs_costs": costs, "oddrugs_histories": [r.cost_history for r in runs],
                                   "first_supported": [r.first_supported_step for r in runs],
                                   "exact_cost": ex.cost, "exact_gap": ex.gap, "exact_time_s": ex_time}
            print(f"{shape} n={n}: oddrugs best {min(costs):.4f} median {statistics.median(costs):.4f}; "
                  f"exact {ex.cost:.5f} gap {ex.gap:.2g} in {ex_time:.2f} s", flush=True)
    print(f"\nOddRuGS: {o.seeds} seeds, {o.steps} steps, stay {o.stay}; centroid '{o.centroid}'; units of the "
          f"reference (radius 4)\n")
    print("| payload | n | OddRuGS best / median / worst | first supported step, median (seeds) | OddRuGS time "
          "| exact cost | exact gap | exact time | exact ≤ best OddRuGS |")
    print("|---|---|---|---|---|---|---|---|---|")
    for shape, n, b, m, w, f, nf, t, ec, gap, et, _msg in rows:
        print(f"| {shape} | {n} | {b:.4f} / {m:.4f} / {w:.4f} | {'-' if f is None else int(f)} ({nf}/{o.seeds}) "
              f"| {t * 1000:.0f} ms | {ec:.5f} | {gap:.2g} | {et:.2f} s | {'yes' if ec <= b + 1e-12 else 'NO'} |")
    if o.json:
        with open(o.json, "w") as f:
            json.dump(raw, f)


if __name__ == "__main__":
    main()
