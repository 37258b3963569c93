"""Convergence of large swarms on user payload files (issue #24, item 7), in the pure closed loop.

For each payload file, swarm size and seed: time to viable, to 1 cm and to 5 mm (CoM error over every live robot),
the final error over every live robot and over the carriers, and carriers / live at the end. The set-up is the
launcher's for a payload file (``--scale 1``, the cluster start, the CoM beacon's range from the payload); the
metrics are the simulator's (swarm_sim.world, swarm_core.invariants).

    python scripts/large_swarms.py --robots 20 --duration 120
    python scripts/large_swarms.py --robots 40 --scale 1.25 --duration 120
    python scripts/large_swarms.py --robots 80 --scale 2.5 --duration 200

"bound" is support.com_reach for the case (robots up to the contact tolerance off the payload): > 0, no support
of that many robots balances the payload (the files at x1 for 40 robots and x2 for 80 are at or beyond it);
< 0, how deep the CoM lies inside what the swarm can reach.
"""
from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

from swarm_agent import methods
from swarm_core import footbot, support
from swarm_core.payload import beacon_range_for, load_payload_file
from swarm_sim.config import WorldConfig
from swarm_sim.placement import initial_poses
from swarm_studies import execution, offline

ROOT = Path(__file__).resolve().parents[1]
FILES = [ROOT / "examples" / "payloads" / f for f in ("convex.yaml", "l_shape.yaml", "offset_com.yaml")]


def one(job) -> dict:
    path, n, seed, duration, method, placement, scale, overrides, algorithm = job
    payload = load_payload_file(path)
    if scale != 1.0:
        from swarm_core.payload import scaled
        payload = scaled(payload, scale)
    starts = initial_poses(payload, n, placement, seed)
    cfg = WorldConfig(seed=seed, publish_odom=True, beacon_range=beacon_range_for(payload, footbot.RAB_RANGE, starts))
    goals = offline.plan_goals(payload, n, placement, seed, algorithm) if methods.get(method).needs_plan else None
    t0 = time.monotonic()
    live_err, t = [], []

    def observe(_world, g):
        t.append(g.t)
        live_err.append(g.live_com_error if g.viable else math.inf)
    r = offline.run(payload, n, duration, placement=placement, seed=seed, method=method, config=cfg,
                    params=overrides, goals=goals, plan_algorithm=algorithm, observe=observe)
    g = r.world.state()
    e = np.asarray(live_err, float)
    e[np.isnan(e)] = math.inf
    t = np.asarray(t)

    def first(mask):
        i = np.flatnonzero(mask)
        return float(t[i[0]]) if len(i) else None

    def settled(mask):
        if not len(mask) or not mask[-1]:
            return None
        bad = np.flatnonzero(~mask)
        return float(t[bad[-1] + 1]) if len(bad) else float(t[0])
    moved, _ = r.world.payload_drift()
    reach = support.com_reach(payload.vertices, payload.com, n, footbot.RADIUS, footbot.CONTACT_TOLERANCE)
    return {"payload": payload.name, "reach_mm": reach * 1000, "robots": n, "seed": seed, "method": method,
            "planner": algorithm if methods.get(method).needs_plan else None,
            "viable_s": first(np.isfinite(e)), "to_1cm_s": first(e <= 0.01), "settled_5mm_s": settled(e <= 0.005),
            "final_live_mm": float(g.live_com_error) * 1000, "final_carriers_mm": float(g.com_error) * 1000,
            "carriers": int(g.contact.sum()), "live": int(g.live.sum()), "drift_mm": moved * 1000,
            "wall_s": round(time.monotonic() - t0, 1)}


def fmt(x, unit="", nd=1):
    return "never" if x is None else f"{x:.{nd}f}{unit}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--payloads", nargs="+", default=[str(f) for f in FILES])
    ap.add_argument("--robots", type=int, nargs="+", default=[20, 40])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--duration", type=float, default=120.0)
    ap.add_argument("--method", default="potential-refine")
    ap.add_argument("--placement", default="cluster")
    ap.add_argument("--planner-algorithm", choices=("oddrugs", "exact"), default="oddrugs",
                    help="the launch plan of the planned methods (swarm-launch's option of that name)")
    ap.add_argument("--scale", type=float, default=1.0, help="enlarge every payload file (40 robots: 1.25, 80: 2.5)")
    execution.add_argument(ap)
    ap.add_argument("--set", nargs="*", default=[], metavar="NAME=VALUE",
                    help="agent parameters (YAML values), e.g. detour=false")
    ap.add_argument("--json", metavar="FILE", help="also write every row as JSON lines")
    o = ap.parse_args()
    import yaml
    overrides = {k: yaml.safe_load(v) for k, _, v in (a.partition("=") for a in o.set)}
    try:                               # bad input: one line before any run starts
        for p in o.payloads:
            load_payload_file(p)
        methods.get(o.method).params_with(overrides)
    except (ValueError, TypeError) as exc:
        ap.error(str(exc))
    jobs = [(p, n, s, o.duration, o.method, o.placement, o.scale, overrides, o.planner_algorithm)
            for p in o.payloads for n in o.robots for s in o.seeds]
    rows, _ = execution.run(one, jobs, execution.scheduler_of(o, ap), "large swarms")
    if o.json:
        Path(o.json).write_text("".join(json.dumps(r) + "\n" for r in rows))
    print("| payload | robots | seed | bound [mm] | viable [s] | to 1 cm [s] | within 5 mm from [s] | final, all live [mm] | "
          "final, carriers [mm] | carriers / live | payload drift [mm] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['payload']} | {r['robots']} | {r['seed']} | {r['reach_mm']:.0f} | {fmt(r['viable_s'])} | "
              f"{fmt(r['to_1cm_s'])} | "
              f"{fmt(r['settled_5mm_s'])} | {r['final_live_mm']:.2f} | {r['final_carriers_mm']:.2f} | "
              f"{r['carriers']} / {r['live']} | {r['drift_mm']:.1f} |")
    ok = [r for r in rows if r["final_live_mm"] <= 5.0 and r["carriers"] == r["live"]]
    print(f"\n{len(ok)} of {len(rows)} runs end within 5 mm over every live robot with every live robot carrying")


if __name__ == "__main__":
    main()
