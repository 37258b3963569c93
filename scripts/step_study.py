"""The paper's step reading (``dispersion: step``), its constants tuned and then measured on held-out seeds (issue #27).

Each variant is a set of agent parameters on top of ``dispersion: step``; each run is the pure closed loop
(swarm_studies.experiments.offline_row: the graph's lockstep run without DDS), ``potential``, the ``around`` start
(the paper's Fig. 2), 60 s. A seed-case meets the paper's claims when, with the paper's metric (every live robot),
it is viable within 10 s of the start and within 3 cm at 30 s; "ours" counts final CoM errors of the robots carrying
within 3 cm.

    python scripts/step_study.py --seeds 0 1 2                 # tuning: every variant
    python scripts/step_study.py --seeds 3 4 5 6 7 8 9 10 --variants before chosen slide
"""
from __future__ import annotations

import argparse
import json

from swarm_studies import execution
from swarm_studies.experiments import PAPER_COM_CM, PAPER_VIABLE_S, Case, offline_row

CASES = [(s, n) for s in ("circle", "square") for n in (3, 5, 10)]
FAST = {"step_turn_gain": 10.0, "step_turn_rate": 4.286}
# the step as it was before this study: a proportional turn (2 /s up to 3 rad/s), 5 mm per unit of |F| up to 5 cm,
# b 0.3, READY robots making room, wall-follow the way the proximity sums say (the one-tick slide is gone in all)
BEFORE = {"step_turn_gain": 2.0, "step_turn_rate": 3.0, "step_gain": 0.005, "step_length": 0.05, "b": 0.3,
          "make_room_speed": 0.05, "step_orient": False}
VARIANTS = {
    "before": BEFORE,
    "fast turn": dict(BEFORE, **FAST),
    "fast turn, no make-room": dict(BEFORE, **FAST, make_room_speed=0.0),
    "fast turn, b 0": dict(BEFORE, **FAST, b=0.0),
    "fast turn, b 0, no make-room": dict(BEFORE, **FAST, b=0.0, make_room_speed=0.0),
    "fast turn, b 1, no make-room": dict(BEFORE, **FAST, b=1.0, make_room_speed=0.0),
    "fast turn, 1 cm/unit, no make-room": dict(BEFORE, **FAST, step_gain=0.01, make_room_speed=0.0),
    "fast, 2 cm/unit": dict(BEFORE, **FAST, step_gain=0.02),
    "fast, 2 cm/unit, orient": dict(BEFORE, **FAST, step_gain=0.02, step_orient=True),
    "fast, 2 cm/unit, orient, b 0": dict(BEFORE, **FAST, step_gain=0.02, step_orient=True, b=0.0),
    "fast, 2 cm/unit, orient, b 0, no make-room": dict(BEFORE, **FAST, step_gain=0.02, step_orient=True, b=0.0,
                                                       make_room_speed=0.0),
    "fast, 1 cm/unit, orient, b 0, no make-room": dict(BEFORE, **FAST, step_gain=0.01, step_orient=True, b=0.0,
                                                       make_room_speed=0.0),
    "fast, 2 cm/unit cap 8 cm, orient, b 0, no make-room": dict(BEFORE, **FAST, step_gain=0.02, step_length=0.08,
                                                                step_orient=True, b=0.0, make_room_speed=0.0),
    "fast, 2 cm/unit, orient, b 0.3, no make-room": dict(BEFORE, **FAST, step_gain=0.02, step_orient=True, b=0.3,
                                                         make_room_speed=0.0),
    "fast, 2 cm/unit, orient, b 0, no make-room, 20 cm/s": dict(BEFORE, **FAST, step_gain=0.02, step_orient=True,
                                                                b=0.0, make_room_speed=0.0, step_speed=0.2),
    "chosen": {},            # the defaults of dispersion: step (DISPERSIONS["step"]): "fast turn, no make-room"
    "slide": None,           # the slide reading, for comparison
    "continuous": "continuous",
}


def one(job):
    name, shape, n, seed, duration = job
    params = VARIANTS[name]
    reading = "slide" if params is None else params if isinstance(params, str) else "step"
    c = Case("potential", reading, "around", shape, n, seed)
    r = offline_row(c, duration, params if isinstance(params, dict) else None)
    paper = (r["live_time_to_viable_s"] is not None and r["live_time_to_viable_s"] <= PAPER_VIABLE_S
             and r["live_com_error_30s_m"] is not None and r["live_com_error_30s_m"] * 100 <= PAPER_COM_CM)
    ours = r["final_com_error_m"] is not None and r["final_com_error_m"] * 100 <= PAPER_COM_CM
    return dict(variant=name, shape=shape, robots=n, seed=seed, paper=paper, ours=ours,
                live_30s_cm=None if r["live_com_error_30s_m"] is None else r["live_com_error_30s_m"] * 100,
                final_cm=None if r["final_com_error_m"] is None else r["final_com_error_m"] * 100)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    ap.add_argument("--duration", type=float, default=60.0)
    execution.add_argument(ap)
    ap.add_argument("--json", metavar="FILE", help="also write every row as JSON lines")
    o = ap.parse_args()
    jobs = [(v, s, n, seed, o.duration) for v in o.variants for s, n in CASES for seed in o.seeds]
    rows, _ = execution.run(one, jobs, execution.scheduler_of(o, ap), "step study")
    if o.json:
        with open(o.json, "w") as f:
            f.writelines(json.dumps(r) + "\n" for r in rows)
    k = len(CASES) * len(o.seeds)
    print(f"seeds {' '.join(map(str, o.seeds))}: {k} seed-cases per variant (circle, square x 3, 5, 10; around)\n")
    print("| variant | paper's claims, paper's metric | final ≤ 3 cm (carrying) | " +
          " | ".join(f"{s} {n}" for s, n in CASES) + " |")
    print("|---|---|---|" + "---|" * len(CASES))
    for v in o.variants:
        mine = [r for r in rows if r["variant"] == v]
        per = [sum(r["paper"] for r in mine if (r["shape"], r["robots"]) == c) for c in CASES]
        print(f"| {v} | {sum(r['paper'] for r in mine)} of {k} | {sum(r['ours'] for r in mine)} of {k} | " +
              " | ".join(f"{x}/{len(o.seeds)}" for x in per) + " |")


if __name__ == "__main__":
    main()
