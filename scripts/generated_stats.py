#!/usr/bin/env python3
"""How the methods do on generated user cases (a script, not a test: figures are printed, never asserted).

The cases of ``tests/scenarios.py`` (the generator behind ``make fuzz``) whose drawn method is ``--method``, run in
the pure closed loop as drawn, or with ``--as`` another method on the same cases. Per case: the final CoM error over
every live robot, carriers / live and the invariants' problems; then the median error and how many end within 5 mm
(all cases, and those of 4 robots or more: 1-3 robots can rarely put their centroid on the CoM).

Usage: scripts/generated_stats.py [--seeds 200] [--method hybrid] [--as potential-refine] [--set NAME=VALUE ...]
"""
from __future__ import annotations

import argparse
import math
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
import scenarios  # noqa: E402  (the generator lives with the tests)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=200, help="seeds 0..N-1 of the generator")
    ap.add_argument("--method", choices=scenarios.METHODS, default="hybrid", help="the cases drawn with this method")
    ap.add_argument("--as", dest="run_as", choices=scenarios.METHODS, help="run those cases with this method instead")
    ap.add_argument("--set", nargs="*", default=[], metavar="NAME=VALUE",
                    help="agent parameters (YAML values) over each case's own, e.g. detour_reversals=4")
    o = ap.parse_args()
    import yaml
    overrides = {k: yaml.safe_load(v) for k, _, v in (a.partition("=") for a in o.set)}
    rows = []
    for seed in range(o.seeds):
        case = scenarios.generate(seed)
        if case.method != o.method:
            continue
        if o.run_as:
            case.method = o.run_as
        case.agent_params = {**case.agent_params, **overrides}
        out, truths = scenarios.run_offline(case, record_every=100)
        problems = scenarios.check_offline(case, out, truths)
        g = truths[-1]
        err = float("inf") if math.isnan(g.live_com_error) else g.live_com_error * 1000   # NaN: nobody carries
        rows.append((case.robots, err))
        print(f"seed {seed:3d}: {case.robots:2d} robots, {case.method}, final {err:7.1f} mm over "
              f"every live robot, carrying {int(g.contact.sum())} of {int(g.live.sum())}"
              + (f"; {'; '.join(problems)}" if problems else ""), flush=True)
    for what, sel in (("all cases", rows), ("4 robots or more", [r for r in rows if r[0] >= 4])):
        errs = [e for _, e in sel]
        if errs:
            print(f"{what}: {len(errs)} cases, median {statistics.median(errs):.1f} mm, within 5 mm "
                  f"{sum(e <= 5 for e in errs)}")


if __name__ == "__main__":
    main()
