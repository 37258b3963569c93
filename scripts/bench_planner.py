#!/usr/bin/env python3
"""Planner benchmark (a script, not a test): like against like.

1. The reference code's discretization in the paper's abstract setting (robots on the listed points,
   ``grasp="vertices"``): a circle of 128 vertices (radius 4) and a box of 124 boundary points, n = 3, 5, 10, 20,
   under both cost definitions (``points``: the mean of the chosen points, the project's; ``hull``: the mean of
   their hull vertices, the reference code's). OddRuGS over many seeds with the paper's rule (stay 0.2) and, as a
   labelled row, the reference code's stay probability (0.35); median and interquartile range; the exact planner's
   cost, proof, gap and time; and the reference code's own medians from ../shared/design/PLANNER_BASELINE.md (hull
   cost, seeds 0-19).
2. General payloads with executable foot-bot plans (the service's default ``grasp="footbot"``: robot centres round
   the outline, 2R + 1 cm apart): the four presets, a jittered hexagon and an L-shape, n = 3, 5, 10, 20.
3. The launch plans of the large-swarm runs (``scripts/large_swarms.py``): the launcher's request
   (``oddrugs_planner.slots.request_fields``) for the example payload files at the sizes and scales of those runs
   (20 robots x1, 40 x1.25, 80 x2.5), OddRuGS over seeds and the exact planner, beside the bound of what any
   support of that many robots can reach (``swarm_core.support.com_reach``; below zero: reachable).

Prints Markdown tables. Usage: scripts/bench_planner.py [--seeds 100] [--time-limit 10] [--quick] [--scheduler ...]
Each row is a Dask task (swarm_studies.execution; one worker per core by default): rows run side by side, so the
exact planner's time column is a time under that load; ``--scheduler local:1`` for times on an idle core.
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from oddrugs_planner import reference
from oddrugs_planner.plan import plan
from swarm_core.payload import make_payload, preset
from swarm_studies import execution

# the reference code's measured medians (hull cost, seeds 0-19), PLANNER_BASELINE.md: (stay 0.35, stay 0.2)
REFERENCE_MEDIANS = {("circle", 3): (1.562, 1.165), ("circle", 5): (1.695, 0.947), ("circle", 10): (1.425, 0.648),
                     ("circle", 20): (1.041, 0.573), ("box", 3): (1.526, 1.001), ("box", 5): (1.653, 1.264),
                     ("box", 10): (0.203, 0.096), ("box", 20): (0.034, 0.000)}


def quartiles(x):
    q = np.percentile(x, [25, 50, 75])
    return f"{q[1]:.3g} [{q[0]:.3g}-{q[2]:.3g}]"


def oddrugs_costs(v, com, n, seeds, stay, **kw):
    return [plan(v, com, n, "oddrugs", stay_probability=stay, seed=s, **kw).cost for s in range(seeds)]


def exact_row(v, com, n, limit, **kw):
    t0 = time.perf_counter()
    r = plan(v, com, n, "exact", time_limit=limit, **kw)
    return r, time.perf_counter() - t0


def reference_row(job) -> str:
    """One row of the first table (one Dask task)."""
    shape, n, centroid, seeds, limit = job
    v = reference.points(shape)
    kw = dict(grasp="vertices", centroid=centroid)
    a = oddrugs_costs(v, (0, 0), n, seeds, 0.2, **kw)
    b = oddrugs_costs(v, (0, 0), n, seeds, 0.35, **kw)
    ex, t = exact_row(v, (0, 0), n, limit, **kw)
    ref = REFERENCE_MEDIANS.get((shape, n)) if centroid == "hull" else None
    return (f"| {shape} | {n} | {centroid} | {quartiles(a)} | {quartiles(b)} | "
            f"{'-' if ref is None else f'{ref[0]:.3g} / {ref[1]:.3g}'} | {ex.cost:.4g} | "
            f"{'yes' if ex.proven else 'no'} | {ex.gap:.2g} | {t:.2f} s |")


def reference_table(o, scheduler):
    jobs = [(shape, n, centroid, o.seeds, o.time_limit) for shape in ("circle", "box") for n in o.sizes
            for centroid in ("points", "hull")]
    rows, _ = execution.run(reference_row, jobs, scheduler, "reference", unit="row")
    print(f"\n### Reference discretization, robots on the listed points (OddRuGS: {o.seeds} seeds, 1000 steps)\n")
    print("| payload | n | cost | OddRuGS, stay 0.2 (the paper): median [IQR] | OddRuGS, stay 0.35 (the reference "
          "code's value): median [IQR] | reference code's medians, stay 0.35 / 0.2 (hull, seeds 0-19) | exact cost "
          "| proven | gap | exact time |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    print("\n".join(rows), flush=True)


def general_payloads():
    rng = np.random.default_rng(3)
    a = np.arange(6) * np.pi / 3
    r = 1.3 * (1 + 0.15 * rng.uniform(-1, 1, 6))
    hexagon = make_payload(np.c_[r * np.cos(a), r * np.sin(a)], (0.11, -0.07), "jittered hexagon")
    el = make_payload([[0, 0], [1.2, 0], [1.2, 0.4], [0.4, 0.4], [0.4, 1.0], [0, 1.0]], (0.35, 0.3), "L-shape")
    return [preset(s) for s in ("circle", "square", "cross", "peanut")] + [hexagon, el]


def footbot_row(job) -> str:
    """One row of the second table (one Dask task)."""
    k, n, seeds, limit = job
    p = general_payloads()[k]
    ex, t = exact_row(p.vertices, p.com, n, limit)
    if not ex.success:
        return f"| {p.name} | {n} | {ex.message} | | | | |"
    costs = np.array(oddrugs_costs(p.vertices, p.com, n, seeds, 0.2)) * 1000
    return (f"| {p.name} | {n} | {ex.cost * 1000:.3g} | {'yes' if ex.proven else 'no'} | {ex.gap * 1000:.2g} "
            f"| {t:.2f} s | {quartiles(costs)} |")


def footbot_table(o, scheduler):
    jobs = [(k, n, o.seeds, o.time_limit) for k in range(len(general_payloads())) for n in o.sizes]
    rows, _ = execution.run(footbot_row, jobs, scheduler, "foot-bot plans", unit="row")
    print(f"\n### Executable foot-bot plans on general payloads (default request: R = 8.5 cm, 1 cm clearance, 128 "
          f"candidates; exact time limit {o.time_limit:g} s; OddRuGS {o.seeds} seeds)\n")
    print("| payload | n | exact CoM error [mm] | proven | gap [mm] | exact time | OddRuGS median [IQR] [mm] |")
    print("|---|---|---|---|---|---|---|")
    print("\n".join(rows), flush=True)


LAUNCH_CASES = ((20, 1.0), (40, 1.25), (80, 2.5))      # scripts/large_swarms.py: robots, payload scale


def launch_payloads():
    from pathlib import Path

    from swarm_core.payload import load_payload_file
    root = Path(__file__).resolve().parents[1] / "examples" / "payloads"
    return [load_payload_file(root / f) for f in ("convex.yaml", "l_shape.yaml", "offset_com.yaml")]


def launch_row(job) -> str:
    """One row of the third table (one Dask task)."""
    from oddrugs_planner import slots
    from swarm_core import footbot, support
    from swarm_core.payload import scaled
    k, n, scale, seeds, limit = job
    payload = scaled(launch_payloads()[k], scale)
    reach = support.com_reach(payload.vertices, payload.com, n, footbot.RADIUS, footbot.CONTACT_TOLERANCE)
    odd = np.array([plan(**slots.request_fields(payload, n, "oddrugs", s)).com_error for s in range(seeds)]) * 1000
    req = slots.request_fields(payload, n, "exact", 0)
    req["time_limit"] = limit
    t0 = time.perf_counter()
    ex = plan(**req)
    t = time.perf_counter() - t0
    return (f"| {payload.name} | {n} | {reach * 1000:.0f} | {quartiles(odd)} | {ex.com_error * 1000:.3g} | "
            f"{'yes' if ex.proven else 'no'} | {t:.1f} s |")


def launch_table(o, scheduler):
    jobs = [(k, n, scale, min(o.seeds, 10), o.time_limit) for k in range(len(launch_payloads()))
            for n, scale in LAUNCH_CASES]
    rows, _ = execution.run(launch_row, jobs, scheduler, "launch plans", unit="row")
    print(f"\n### Launch plans of the large-swarm runs (the launcher's request; OddRuGS {min(o.seeds, 10)} seeds; "
          f"exact time limit {o.time_limit:g} s)\n")
    print("| payload | n | bound [mm] | OddRuGS CoM error median [IQR] [mm] | exact CoM error [mm] | proven | "
          "exact time |")
    print("|---|---|---|---|---|---|---|")
    print("\n".join(rows), flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--sizes", type=int, nargs="+", default=[3, 5, 10, 20])
    ap.add_argument("--time-limit", type=float, default=10.0, help="exact planner limit per case [s]")
    ap.add_argument("--quick", action="store_true", help="20 seeds, 2 s limit")
    ap.add_argument("--only", choices=("reference", "footbot", "launch"), help="one of the three tables")
    execution.add_argument(ap)
    o = ap.parse_args()
    scheduler = execution.scheduler_of(o, ap)
    if o.quick:
        o.seeds, o.time_limit = 20, 2.0
    t0 = time.perf_counter()
    if o.only in (None, "reference"):
        reference_table(o, scheduler)
    if o.only in (None, "footbot"):
        footbot_table(o, scheduler)
    if o.only in (None, "launch"):
        launch_table(o, scheduler)
    print(f"\n({time.perf_counter() - t0:.0f} s in all)")


if __name__ == "__main__":
    main()
