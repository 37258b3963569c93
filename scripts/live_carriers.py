"""Does every live robot carry after one of them dies? (issue #24, item 5), in the pure closed loop.

One stop fault (default ``fb3:stop@20``), 10 robots, ``potential-refine``, each payload preset and seed: whether
every live robot ends touching the payload, the CoM error over every live robot and over the carriers.

    python scripts/live_carriers.py                      # peanut, cross, square x seeds 0-9, 90 s
"""
from __future__ import annotations

import argparse

from swarm_core.payload import preset
from swarm_studies import execution, offline


def one(job):
    shape, seed, n, duration, method, fault = job
    r = offline.run(preset(shape), n, duration, seed=seed, method=method, fault_specs=[fault])
    g = r.world.state()
    idle = [name for name, live, c in zip(g.names, g.live, g.contact) if live and not c]
    return shape, seed, float(g.live_com_error) * 1000, float(g.com_error) * 1000, idle


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--shapes", nargs="+", default=["peanut", "cross", "square"])
    ap.add_argument("--seeds", type=int, nargs="+", default=list(range(10)))
    ap.add_argument("--robots", type=int, default=10)
    ap.add_argument("--duration", type=float, default=90.0)
    ap.add_argument("--method", default="potential-refine")
    ap.add_argument("--fault", default="fb3:stop@20")
    execution.add_argument(ap)
    o = ap.parse_args()
    jobs = [(s, k, o.robots, o.duration, o.method, o.fault) for s in o.shapes for k in o.seeds]
    rows, _ = execution.run(one, jobs, execution.scheduler_of(o, ap), "live carriers")
    print("| payload | seed | CoM error, all live [mm] | CoM error, carriers [mm] | live robots not carrying |")
    print("|---|---|---|---|---|")
    for shape, seed, live, carriers, idle in rows:
        print(f"| {shape} | {seed} | {live:.2f} | {carriers:.2f} | {', '.join(idle) or '-'} |")
    print(f"\nevery live robot carries in {sum(not r[4] for r in rows)} of {len(rows)}; CoM error over all live robots "
          f"<= 5 mm in {sum(r[2] <= 5.0 for r in rows)} of {len(rows)}")


if __name__ == "__main__":
    main()
