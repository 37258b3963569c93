"""``swarm-experiments --resilience``: robots fail, leave, join and misbehave at 20 s, on the real graph.

Every method on each payload with 10 robots, 120 simulated seconds, each run through the real launcher with its
faults (``--fault``) or malicious agent (``--malicious``) and recorded to its own bag; every figure from the bags:
how long after the event the swarm is viable again for good, the CoM error of the carriers at 60 and 120 s, the
load-share spread at the end. Writes ``resilience.md``, ``resilience.csv`` and ``resilience-<method>.png`` (CoM error
over time, one line per scenario, the event marked).
"""
from __future__ import annotations

import csv
import functools
import math
from pathlib import Path

import numpy as np

from swarm_bags.bag import load_run, summary
from swarm_core.timeline import value_at

from . import execution
from .sweep import GraphRun, probe, reusable, run_graph

EVENT_T = 20.0
DURATION = 120.0
ROBOTS = 10
NO_DEFENCE = {"distrust": False}                                   # the agents' parameters without the defence
NO_ADAPTATION = {"distrust": False, "ghosts": False, "replan": False}   # ... and without any adaptation
SCENARIOS = {                    # name -> launcher arguments ("agents:" + a key of AGENT_PARAMS: a parameter file)
    "none": [],
    "stop 1": ["--fault", "fb3:stop@20"],
    "stop 3": ["--fault", "fb1:stop@20", "--fault", "fb4:stop@20", "--fault", "fb7:stop@20"],
    "remove 1": ["--fault", "fb3:remove@20"],
    "remove 2": ["--fault", "fb1:remove@20", "--fault", "fb5:remove@20"],
    "remove 3": ["--fault", "fb1:remove@20", "--fault", "fb4:remove@20", "--fault", "fb7:remove@20"],
    "join 1": ["--fault", "fb9:join@20"],
    "liar": ["--malicious", "fb3:lie"],
    "liar, no defence": ["--malicious", "fb3:lie", "agents:no defence"],
    "pusher": ["--malicious", "fb3:push"],
    "pusher, no defence": ["--malicious", "fb3:push", "agents:no defence"],
    "dragger": ["--malicious", "fb3:drag"],
    "dragger, no defence": ["--malicious", "fb3:drag", "agents:no defence"],
}
AGENT_PARAMS = {"no defence": NO_DEFENCE, "no adaptation": NO_ADAPTATION}
# the defence acts where an agent uses its peers' announcements to balance or to wait (the refinement, the hybrid's
# HOLD): potential has no positioning sensor to check them with, and oddrugs holds its slot whatever the others say
DEFENCE_METHODS = ("potential-refine", "hybrid")


def applies(method: str, scenario: str) -> bool:
    return "no defence" not in scenario or method in DEFENCE_METHODS
COLUMNS = ["method", "scenario", "shape", "seed", "viable_again_s", "com_error_60s_m", "com_error_120s_m",
           "load_share_spread", "final_viable", "live_robots", "live_not_carrying", "live_com_error_120s_m", "bag"]


def slug(s: str) -> str:
    return s.replace(" ", "").replace(",", "-")


def launcher_args(scenario: str, folder: Path) -> tuple[list, tuple]:
    """The launcher arguments of ``scenario`` and the files they name: its agent parameters (if any) as a parameter
    file in ``folder``, as (path, text)."""
    import yaml
    out, files = [], []
    for a in SCENARIOS[scenario]:
        if a.startswith("agents:"):
            name = a.partition(":")[2]
            f = folder / f"agents-{slug(name)}.yaml"
            text = yaml.safe_dump({"/**/agent": {"ros__parameters": AGENT_PARAMS[name]}})
            f.write_text(text)
            out += ["--params", str(f)]
            files.append((str(f), text))
        else:
            out.append(a)
    return out, tuple(files)


def viable_again(t, viable, after: float):
    """Seconds from ``after`` until the swarm is viable for good (0: it never stopped being); None if not at the end."""
    if not len(viable) or not viable[-1]:
        return None
    bad = np.flatnonzero(~viable & (t >= after - 1e-9))
    return 0.0 if not len(bad) else float(t[bad[-1] + 1] - after)


def row(method, scenario, shape, seed, bag: Path) -> dict:
    s = summary(bag)
    d = load_run(bag)
    return {"method": method, "scenario": scenario, "shape": shape, "seed": seed,
            "viable_again_s": viable_again(d.t, d.viable, EVENT_T),
            "com_error_60s_m": value_at(d.t, d.com_error, 60.0), "com_error_120s_m": value_at(d.t, d.com_error, DURATION),
            "load_share_spread": s["load_share_spread"], "final_viable": s["final_viable"],
            "live_robots": s["live_robots"], "live_not_carrying": len(s["live_not_carrying"]),
            "live_com_error_120s_m": s["final_live_com_error_m"], "bag": str(bag)}


def bag_path(bags: Path, case) -> Path:
    method, scenario, shape, seed = case
    return bags / f"resilience-{method}-{slug(scenario)}-{shape}-s{seed}.mcap"


def graph_run(case, bags: Path, logs: Path, probe_file: str) -> GraphRun:
    """The case as a task of the study (swarm_studies.sweep), with its agent parameter file, if any."""
    method, scenario, shape, seed = case
    args, files = launcher_args(scenario, logs)
    return GraphRun(["--method", method, "--shape", shape, "--robots", str(ROBOTS), "--seed", str(seed), *args],
                    str(bag_path(bags, case)), str(logs), probe_file, DURATION,
                    functools.partial(row, method, scenario, shape, seed), files)


def _cell(r) -> str:
    def cm(x):
        return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x * 100:.2f}"
    va = r["viable_again_s"]
    idle = int(r.get("live_not_carrying") or 0)          # (rows of older studies have no such column)
    return f"{'never' if va is None else f'{va:.1f}'} / {cm(r['com_error_60s_m'])} / {cm(r['com_error_120s_m'])}" + (
        f" ({idle} live not carrying: {cm(r.get('live_com_error_120s_m'))} over all live)" if idle else "")


def write_markdown(path: Path, title: str, intro: str, shapes, methods, scenarios, cell) -> None:
    """A table of ``cell(method, scenario, shape)``, one row per method and scenario, one column per payload."""
    lines = [f"# {title}", "", intro, "", "| method | scenario | " + " | ".join(shapes) + " |",
             "|---|---|" + "---|" * len(shapes)]
    lines += [f"| {m} | {sc} | " + " | ".join(cell(m, sc, s) for s in shapes) + " |"
              for m in methods for sc in scenarios if applies(m, sc)]
    path.write_text("\n".join(lines) + "\n")


def write_table(rows, path: Path, methods, shapes):
    by = {(r["method"], r["scenario"], r["shape"]): r for r in rows if int(r["seed"]) == 0}
    write_markdown(path, "Resilience on the real graph (generated by swarm-experiments --resilience; seed 0)", (
             f"{ROBOTS} robots, {DURATION:g} s, the event at {EVENT_T:g} s (faults: `--fault`; malicious agents: "
             "`--malicious`, from the start). Each cell: seconds after 20 s until the swarm is viable for good "
             "(0: it never stopped being) / CoM error of the carriers at 60 s / at 120 s [cm]. Robots: fb1, fb3, "
             "fb4, fb5, fb7 fail, fb9 joins; fb3 is the malicious agent. A cell also says how many live robots do "
             "not carry at the end, and the CoM error over all live robots then. The agents' adaptation as it is by "
             "default "
             "(docs/controller.md): `potential-refine` and `hybrid` refine among the robots they hear and remember "
             "silent bodies (`ghosts`); `oddrugs` and `hybrid` re-plan through `/plan_grasp` (`replan`); `potential` "
             "(the paper's, no positioning sensor) does neither, and `adapt` (re-disperse from DONE) is off. "
             "'no defence': the agents' `distrust` off (they believe every announcement)."), shapes, methods,
        SCENARIOS, lambda m, sc, s: _cell(by[(m, sc, s)]) if (m, sc, s) in by else "-")


def figures(rows, out: Path, methods, shapes):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    by = {(r["method"], r["scenario"], r["shape"]): r for r in rows if int(r["seed"]) == 0}
    for m in methods:
        fig, axes = plt.subplots(1, len(shapes), figsize=(5.5 * len(shapes), 3.8), squeeze=False)
        for ax, s in zip(axes[0], shapes):
            for sc in SCENARIOS:
                r = by.get((m, sc, s))
                if r is None or not Path(r["bag"]).exists():
                    continue
                d = load_run(r["bag"])
                ax.plot(d.t, np.where(np.isfinite(d.com_error), d.com_error, np.nan) * 100, lw=1,
                        color=colors[list(SCENARIOS).index(sc.partition(",")[0]) % len(colors)], label=sc,
                        ls="--" if "no defence" in sc else "-")
            ax.axvline(EVENT_T, color="tab:red", lw=0.8, ls="-", alpha=0.6)
            ax.annotate("event", (EVENT_T, 1.0), xycoords=("data", "axes fraction"), rotation=90, va="top",
                        ha="right", fontsize=7, color="tab:red")
            for cm, ls in ((1.0, "--"), (3.0, "-.")):
                ax.axhline(cm, color="0.4", ls=ls, lw=0.7)
            ax.set_yscale("log")
            ax.set_title(f"{s}, {ROBOTS} robots")
            ax.set_xlabel("time [s]")
            ax.set_ylabel("CoM error of the carriers [cm]")
            ax.grid(True, which="both", alpha=0.3)
        axes[0][-1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
        fig.suptitle(f"resilience, method '{m}' (seed 0)")
        fig.tight_layout()
        fig.savefig(out / f"resilience-{m}.png", dpi=90)
        plt.close(fig)


def run(methods, shapes, seeds: int, scheduler: str, out: Path, bags: Path, resume: bool, scenarios=None,
        report_only: bool = False) -> int:
    """The study (``scenarios``: a subset of SCENARIOS' names); ``report_only``: no runs, the tables and figures
    from the complete bags there are (the missing cells '-')."""
    out.mkdir(parents=True, exist_ok=True)
    logs = bags / "logs"
    logs.mkdir(parents=True, exist_ok=True)
    todo = [(m, sc, s, seed) for m in methods for sc in SCENARIOS if applies(m, sc) and sc in (scenarios or SCENARIOS)
            for s in shapes for seed in range(seeds)]
    rows, pending = [], []
    for c in todo:
        if (resume or report_only) and reusable(bag_path(bags, c)):
            rows.append(row(*c, bag_path(bags, c)))
        else:
            pending.append(c)
    if report_only:
        pending = []
    with probe(bags) as probe_file:
        new, errors = run_graph([graph_run(c, bags, logs, probe_file) for c in pending], scheduler, "resilience",
                                len(rows), len(todo), label=lambda j: Path(j.bag).stem)
    rows += new
    order = {m: i for i, m in enumerate(methods)}
    rows.sort(key=lambda r: (order[r["method"]], list(SCENARIOS).index(r["scenario"]), r["shape"], r["seed"]))
    with open(out / "resilience.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    write_table(rows, out / "resilience.md", methods, shapes)
    figures(rows, out, methods, shapes)
    print(f"{len(rows)} runs; results in {out}/resilience.md, resilience.csv, resilience-<method>.png")
    return 1 if errors else 0


# ---- the adaptation switched off, on every payload (the pure closed loop) ----------------------------------------
OFFLINE_SCENARIOS = ("stop 1", "stop 3", "remove 1", "remove 3")
OFFLINE_METHODS = ("potential-refine", "oddrugs", "hybrid")   # potential has no adaptation to switch off
OFFLINE_COLUMNS = ["method", "scenario", "shape", "seed", "adaptation", "viable_again_s", "com_error_60s_m",
                   "com_error_120s_m", "final_viable", "live_not_carrying", "live_com_error_120s_m"]


def offline_case(case) -> dict:
    """One run of the pure closed loop (swarm_studies.offline): (method, scenario, shape, seed, adapting)."""
    from swarm_agent import methods as agent_methods
    from swarm_core.payload import preset

    from . import offline
    method, scenario, shape, seed, adapting = case
    args = SCENARIOS[scenario]
    specs = [args[i + 1] for i, a in enumerate(args) if a == "--fault"]
    p = preset(shape)
    goals = offline.plan_goals(p, ROBOTS, seed=seed) if agent_methods.get(method).needs_plan else None
    r = offline.run(p, ROBOTS, DURATION, seed=seed, method=method, goals=goals, fault_specs=specs,
                    params=None if adapting else dict(NO_ADAPTATION))
    t, viable = np.array(r.t), np.array(r.viable)
    g = r.world.state()
    return {"method": method, "scenario": scenario, "shape": shape, "seed": seed,
            "adaptation": "on" if adapting else "off", "viable_again_s": viable_again(t, viable, EVENT_T),
            "com_error_60s_m": value_at(t, np.array(r.com_error), 60.0),
            "com_error_120s_m": float(r.com_error[-1]), "final_viable": bool(viable[-1]),
            "live_not_carrying": int((g.live & ~g.contact).sum()), "live_com_error_120s_m": float(g.live_com_error)}


def run_offline(methods, shapes, seeds: int, scheduler: str, out: Path, report_only: bool = False) -> int:
    """Every method, payload and fault scenario with the agents' adaptation on (their defaults) and off
    (NO_ADAPTATION), in the pure closed loop, as Dask tasks; writes ``resilience-offline.md`` and ``.csv``
    (``report_only``: the table again from the csv there is)."""
    out.mkdir(parents=True, exist_ok=True)
    methods = [m for m in methods if m in OFFLINE_METHODS]
    if report_only:
        rows = list(csv.DictReader(open(out / "resilience-offline.csv", newline="")))
        methods = [m for m in methods if any(r["method"] == m for r in rows)]
        shapes = [s for s in shapes if any(r["shape"] == s for r in rows)]
        seeds = len({r["seed"] for r in rows})
    else:
        cases = [(m, sc, s, seed, a) for m in methods for sc in OFFLINE_SCENARIOS for s in shapes
                 for seed in range(seeds) for a in (True, False)]
        rows, _ = execution.run(offline_case, cases, scheduler, "resilience (offline)",
                                label=lambda c: f"{c[0]} {c[1]} {c[2]} s{c[3]} {'on' if c[4] else 'off'}")
        with open(out / "resilience-offline.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=OFFLINE_COLUMNS)
            w.writeheader()
            w.writerows(rows)
    by = {(r["method"], r["scenario"], r["shape"], int(r["seed"]), r["adaptation"]): r for r in rows}

    def cell(m, sc, s):
        def med(key, a):
            return f"{100 * float(np.median([float(by[(m, sc, s, k, a)][key]) for k in range(seeds)])):.2f}"
        idle = [sum(int(by[(m, sc, s, k, a)]["live_not_carrying"]) > 0 for k in range(seeds)) for a in ("on", "off")]
        return (f"{med('com_error_120s_m', 'on')} / {med('com_error_120s_m', 'off')} (all live: "
                f"{med('live_com_error_120s_m', 'on')} / {med('live_com_error_120s_m', 'off')})"
                + (f"; live not carrying in {idle[0]} / {idle[1]} of {seeds}" if any(idle) else ""))
    write_markdown(
        out / "resilience-offline.md",
        "Resilience with the adaptation on and off (the pure closed loop; generated by swarm-experiments "
        "--resilience --offline)",
        (f"{ROBOTS} robots, {DURATION:g} s, the faults at {EVENT_T:g} s as in resilience.md, every payload, "
             f"{seeds} seed(s) (medians over them). Each cell: the carriers' CoM error at {DURATION:g} s [cm] with "
             "the agents' adaptation as by default / with it off (`ghosts`, `distrust` and `replan` false); in "
             "brackets the same over every live robot (the paper's metric); then, where it happens, in how many "
             "seeds a live robot ends without carrying (on / off). This is `swarm_studies.offline` (World and the "
             "controllers in one process, the planner's pure core for the plans), not the ROS graph: the same "
             "controller code, for breadth. Regenerate: `swarm-experiments --resilience --offline --seeds "
             f"{seeds}` ({len(rows)} runs; 13 minutes on 2 cores with 3 seeds)."),
        shapes, methods, OFFLINE_SCENARIOS, cell)
    print(f"{len(rows)} runs; results in {out}/resilience-offline.md and .csv")
    return 0
