#!/usr/bin/env python3
"""Do two or more studies' ``runs.csv`` (or ``runs-offline.csv``) agree? Every deterministic column (all but the
wall clock's ``real_time_factor`` and the ``bag`` path: swarm_studies.experiments.DETERMINISTIC), row by row.

    python scripts/compare_runs.py runs-a/runs.csv runs-b/runs.csv [...]

Prints the differing cells (none: "identical") and exits 1 when any differ.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from swarm_studies.experiments import DETERMINISTIC, read_rows


def key(r) -> tuple:
    return r["method"], r["dispersion"], r["placement"], r["shape"], r["robots"], r["seed"]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("files", nargs="+", type=Path)
    o = ap.parse_args()
    if len(o.files) < 2:
        ap.error("give at least two files")
    first = {key(r): r for r in read_rows(o.files[0])}
    bad = 0
    for f in o.files[1:]:
        other = {key(r): r for r in read_rows(f)}
        if set(other) != set(first):
            print(f"{f}: other runs than {o.files[0]} (missing {len(set(first) - set(other))}, extra "
                  f"{len(set(other) - set(first))})")
            bad += 1
            continue
        for k in sorted(first):
            diff = [c for c in DETERMINISTIC if first[k][c] != other[k][c]]
            for c in diff:
                print(f"{f}: {'-'.join(map(str, k))}: {c} {first[k][c]!r} != {other[k][c]!r}")
            bad += bool(diff)
        if not bad:
            print(f"{f}: identical to {o.files[0]} in every deterministic column ({len(first)} runs, "
                  f"{len(DETERMINISTIC)} columns)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
