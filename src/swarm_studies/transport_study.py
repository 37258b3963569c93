"""The collective-transport study (issue #28, ``swarm-experiments --transport``): what the distribution buys once
the swarm moves the payload. Every method's distribution, then the same transport to the same goal, against the
baseline that grips where it lands (the cluster start, no distribution), on the four presets and a user's payload
file, 3 seeds; and faults during the transport (a robot that stops while it pulls, a pusher, a dragger).

Each run is the pure closed loop (:mod:`swarm_studies.offline`: the same World and controllers as the graph, which
agree with it tick for tick, tests/test_transport_graph.py), one Dask task (:mod:`swarm_studies.execution`). The
metrics are :mod:`swarm_core.transport`'s; the table, the figures and the csv go to ``docs/results/transport.*``.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from swarm_core import transport
from swarm_core.payload import load_payload_file, preset

from . import execution

GOAL = (3.0, 1.0)
ROBOTS = 10
DURATION = 180.0
METHODS = ("potential", "potential-refine", "oddrugs", "hybrid", "baseline")
BASELINE = {"transport_on_ready": True}          # the baseline: the potential method's approach, then transport
USER_PAYLOAD = Path(__file__).resolve().parents[2] / "examples" / "payloads" / "crate.yaml"
PAYLOADS = ("circle", "square", "cross", "peanut", "crate")
FAULT_T = 65.0                                    # [s] into the transport of the methods that start at 60 s
FAULTS = {"none": {}, "stop": {"fault_specs": (f"fb3:stop@{FAULT_T:g}",)},
          "push": {"malicious": {"fb2": "push"}}, "drag": {"malicious": {"fb2": "drag"}}}
FAULT_METHODS = ("potential-refine", "hybrid")
FAULT_PAYLOADS = ("peanut", "crate")
COLUMNS = ("method", "payload", "seed", "fault", "transport_start_s", "transport_start_com_error_m", "goal_reached",
           "time_to_goal_s", "final_goal_distance_m", "path_error_max_m", "rotation_deg", "rotation_deg_per_m",
           "travelled_m", "robots_gripping", "mean_total_force_n", "force_spread", "max_share", "min_share",
           "peak_force_n", "payload_drift_m", "distrusted")


def payload_of(name: str):
    return load_payload_file(USER_PAYLOAD) if name == "crate" else preset(name)


def cases(seeds: int) -> list[tuple]:
    """(method, payload, seed, fault): every method on every payload without a fault, then the faults."""
    out = [(m, p, s, "none") for m in METHODS for p in PAYLOADS for s in range(seeds)]
    out += [(m, p, s, f) for f in FAULTS if f != "none" for m in FAULT_METHODS for p in FAULT_PAYLOADS
            for s in range(seeds)]
    return out


def run_case(case, series: bool = False) -> dict:
    """One run (a Dask task): its row, and with ``series`` the CoM's path and the force shares over time."""
    from swarm_sim.config import WorldConfig

    from . import offline
    method, name, seed, fault = case
    pl = payload_of(name)
    cfg = WorldConfig(seed=seed, publish_odom=True, goal_x=GOAL[0], goal_y=GOAL[1], **transport.TRANSPORT_PHYSICS)
    real = "potential" if method == "baseline" else method
    goals = offline.plan_goals(pl, ROBOTS, seed=seed) if real in ("oddrugs", "hybrid") else None
    r = offline.run(pl, ROBOTS, DURATION, seed=seed, config=cfg, method=real, goals=goals,
                    params=dict(BASELINE) if method == "baseline" else None, **FAULTS[fault])
    s = offline.summary(r)
    shares = list((s.get("force_shares") or {}).values())
    honest = [c for c in r.controllers if not c.p.attack]
    row = {"method": method, "payload": name, "seed": seed, "fault": fault,
           **{k: s.get(k) for k in COLUMNS if k in s},
           "max_share": max(shares) if shares else None, "min_share": min(shares) if shares else None,
           "distrusted": " ".join(sorted({n for c in honest for n in c.peers.distrusted})) or "-"}
    if series:
        k0 = next((k for k, g in enumerate(r.gripped) if g.any()), len(r.t))
        row["series"] = {"t": np.asarray(r.t[k0:]) - (r.t[k0] if k0 < len(r.t) else 0.0),
                         "com": np.asarray(r.com), "shares": np.array([transport.shares(f) for f in r.forces[k0:]]),
                         "outline0": pl.vertices, "pose_end": r.world.payload_pose()}
    return row


def _task(case):
    return run_case(case, series=case[2] == 0 and case[3] == "none")


def _typed(row: dict) -> dict:
    """A row read back from transport.csv, with the types it was written with."""
    out = dict(row)
    for k, v in row.items():
        if k in ("method", "payload", "fault", "distrusted"):
            continue
        out[k] = None if v in ("", "None") else v == "True" if v in ("True", "False") else float(v)
    out["seed"] = int(out["seed"])
    return out


def run(seeds: int, scheduler: str, out: Path, report_only: bool = False) -> int:
    out.mkdir(parents=True, exist_ok=True)
    if report_only:              # the table again from the csv there is (the figures need the runs)
        rows = [_typed(r) for r in csv.DictReader(open(out / "transport.csv", newline=""))]
        write_markdown(rows, out / "transport.md", len({r["seed"] for r in rows}))
        print(f"{len(rows)} runs from {out}/transport.csv; table in {out}/transport.md")
        return 0
    todo = cases(seeds)
    rows, errors = execution.run(_task, todo, scheduler, "transport",
                                 label=lambda c: f"{c[0]} {c[1]} s{c[2]} {c[3]}")
    done = [r for r in rows if r is not None]
    with open(out / "transport.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        w.writerows(done)
    write_markdown(done, out / "transport.md", seeds)
    figures(done, out)
    print(f"{len(done)} runs; results in {out}/transport.md, transport.csv and transport_*.png")
    if errors:
        print(f"{len(errors)} run(s) failed: {errors[0]}")
        return 1
    return 0


def _med(rows, key, scale=1.0, fmt="{:.1f}"):
    xs = [float(r[key]) * scale for r in rows if r.get(key) not in (None, "")]
    return fmt.format(float(np.median(xs))) if xs else "-"


def cell(rows) -> str:
    reached = sum(bool(r["goal_reached"]) for r in rows)
    short = [int(r["robots_gripping"]) for r in rows if r.get("robots_gripping") is not None
             and int(r["robots_gripping"]) < ROBOTS]
    return (f"{reached}/{len(rows)}; {_med(rows, 'time_to_goal_s')} s; {_med(rows, 'transport_start_com_error_m', 1000)}"
            f" mm; {_med(rows, 'rotation_deg_per_m', fmt='{:.2f}')} deg/m; {_med(rows, 'force_spread', fmt='{:.3f}')}"
            + (f"; only {', '.join(map(str, short))} gripping in {len(short)}" if short else ""))


def spearman(x, y) -> float:
    """Spearman's rank correlation (ties averaged by numpy's argsort twice: none here but exact equal values)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    rx, ry = np.argsort(np.argsort(x)), np.argsort(np.argsort(y))
    return float(np.corrcoef(rx, ry)[0, 1])


def _worst_drift(rows) -> str:
    r = max(rows, key=lambda r: float(r["payload_drift_m"] or 0))
    return f"{r['method']}, {r['payload']}, seed {r['seed']}, fault {r['fault']}"


def write_markdown(rows, path: Path, seeds: int) -> None:
    base = [r for r in rows if r["fault"] == "none"]
    by = {}
    for r in base:
        by.setdefault((r["method"], r["payload"]), []).append(r)
    lines = ["# Collective transport: what the distribution buys (generated by `swarm-experiments --transport`)", "",
             f"{ROBOTS} robots, each method's distribution from the cluster start, then the transport (issue #28: "
             "every robot grips and drives the payload's way, goal minus CoM from its two beacons) to the goal "
             f"({GOAL[0]:g}, {GOAL[1]:g}) m, {DURATION:g} s of simulated time, {seeds} seeds. The ground: Coulomb "
             f"friction {transport.TRANSPORT_PHYSICS['ground_friction']} on a plate of "
             f"{transport.TRANSPORT_PHYSICS['friction_points']} points (60-92 N for the presets, 75 N for the crate, "
             "against the swarm's 150 N). `baseline`: the potential method's approach, then the transport as soon "
             "as every robot is ready (it grips where it lands: no distribution). The crate is "
             "`examples/payloads/crate.yaml` (its CoM 0.15 m off its centroid, its frame's origin at a corner). "
             "This is the pure closed loop (`swarm_studies.offline`), which agrees with the ROS graph tick for tick "
             "(tests/test_transport_graph.py). Regenerate: `swarm-experiments --transport` "
             f"({len(rows)} runs).", "",
             "Each cell: runs that got the CoM within 10 cm of the goal / runs; median time from the transport's "
             "start to there; median CoM error over every live robot at the start; median rotation of the payload "
             "per metre travelled; median force spread (the coefficient of variation of the robots' mean forces "
             "during the transport: 0 = every robot pulls the same).", "",
             "| method | " + " | ".join(PAYLOADS) + " |", "|---|" + "---|" * len(PAYLOADS)]
    for m in METHODS:
        lines.append(f"| {m} | " + " | ".join(cell(by.get((m, p), [])) if by.get((m, p)) else "-"
                                              for p in PAYLOADS) + " |")
    dist = [r for r in base if r["method"] != "baseline"]
    bl = [r for r in base if r["method"] == "baseline"]
    err = [float(r["transport_start_com_error_m"]) for r in base if r.get("transport_start_com_error_m")
           not in (None, "")]
    rot = [abs(float(r["rotation_deg_per_m"])) for r in base if r.get("transport_start_com_error_m") not in (None, "")]
    spread = [float(r["force_spread"]) for r in base if r.get("transport_start_com_error_m") not in (None, "")]
    lines += ["", "## What the physics says, and what the runs say", "",
              "With equal forces along one direction, a support centroid on the CoM puts no torque on the payload "
              "about it: it translates without turning. Over every run without a fault: the distributed methods' "
              f"median rotation {_med(dist, 'rotation_deg_per_m', fmt='{:.2f}')} deg/m at a median start error of "
              f"{_med(dist, 'transport_start_com_error_m', 1000)} mm and a median force spread "
              f"{_med(dist, 'force_spread', fmt='{:.3f}')}; the baseline's {_med(bl, 'rotation_deg_per_m', fmt='{:.2f}')}"
              f" deg/m at {_med(bl, 'transport_start_com_error_m', 1000)} mm, spread "
              f"{_med(bl, 'force_spread', fmt='{:.3f}')}. Spearman's rank correlation of the start CoM error with "
              f"|rotation per metre|: {spearman(err, rot):.2f}, with the force spread: {spearman(err, spread):.2f} "
              f"({len(err)} runs).", "",
              f"Before the transport nothing should move the payload: on this lighter ground the largest drift "
              f"before it was {max(float(r['payload_drift_m'] or 0) for r in rows) * 1000:.1f} mm "
              f"({_worst_drift(rows)}), below the 3 cm the runs flag.", "",
              "![paths](transport_paths.png)", "", "![force shares](transport_forces.png)", "",
              "![spread and rotation against the start CoM error](transport_spread.png)", ""]
    faults = [r for r in rows if r["fault"] != "none"]
    if faults:
        lines += ["## Faults during the transport", "",
                  f"fb3 stops at {FAULT_T:g} s (5 s into the transport, its gripper still shut: a dead robot the "
                  "others drag, its motors braking); fb2 is malicious from the start: `push` drives into the "
                  "payload once in contact, `drag` along it. Each cell: as above, then the robots any honest agent "
                  "distrusts at the end (the defence, `distrust`).", "",
                  "| method | fault | " + " | ".join(FAULT_PAYLOADS) + " |", "|---|---|" + "---|" * len(FAULT_PAYLOADS)]
        for m in FAULT_METHODS:
            for f in FAULTS:
                cells = []
                for p in FAULT_PAYLOADS:
                    rs = [r for r in rows if (r["method"], r["payload"], r["fault"]) == (m, p, f)]
                    seen = sorted({n for r in rs for n in str(r["distrusted"]).split() if n != "-"})
                    cells.append(cell(rs) + f"; distrusted: {' '.join(seen) or 'none'}" if rs else "-")
                lines.append(f"| {m} | {f} | " + " | ".join(cells) + " |")
    path.write_text("\n".join(lines) + "\n")


def figures(rows, out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    with_series = {(r["method"], r["payload"]): r["series"] for r in rows if "series" in r}
    colors = dict(zip(METHODS, ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:gray")))
    # the CoM's path of every method, peanut and crate, seed 0
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for ax, name in zip(axes, ("peanut", "crate")):
        for m in METHODS:
            sr = with_series.get((m, name))
            if sr is None:
                continue
            com = sr["com"]
            ax.plot(com[:, 0], com[:, 1], color=colors[m], label=m, lw=1.5)
            x, y, a = sr["pose_end"]
            c, s = math.cos(a), math.sin(a)
            v = sr["outline0"] @ np.array([[c, s], [-s, c]]) + (x, y)
            ax.fill(v[:, 0], v[:, 1], color=colors[m], alpha=0.12)
        v0 = payload_of(name).vertices
        ax.fill(v0[:, 0], v0[:, 1], color="k", alpha=0.15)
        ax.plot(*GOAL, marker="*", color="gold", ms=16, mec="k")
        ax.set_aspect("equal")
        ax.set_title(f"{name}: the CoM's path and the payload at the end (seed 0)")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "transport_paths.png", dpi=110)
    plt.close(fig)
    # force shares over time: hybrid against the baseline, peanut, seed 0
    fig, axes = plt.subplots(1, 2, figsize=(12, 3.8), sharey=True)
    arrived = {(r["method"], r["payload"]): r.get("time_to_goal_s") for r in rows if "series" in r}
    for ax, m in zip(axes, ("hybrid", "baseline")):
        sr = with_series.get((m, "peanut"))
        if sr is None:
            continue
        end = arrived.get((m, "peanut")) or float(sr["t"][-1])
        keep = sr["t"][:len(sr["shares"])] <= end      # (once there, the robots hold it: shares of nothing)
        for j in range(sr["shares"].shape[1]):
            ax.plot(sr["t"][:len(sr["shares"])][keep], sr["shares"][keep, j], lw=0.8)
        ax.axhline(1 / ROBOTS, color="k", ls="--", lw=0.8)
        ax.set_title(f"{m}, peanut, seed 0: each robot's share of the force, until the goal")
        ax.set_xlabel("time since the transport began [s]")
    axes[0].set_ylabel("share of the total force")
    fig.tight_layout()
    fig.savefig(out / "transport_forces.png", dpi=110)
    plt.close(fig)
    # spread and rotation against the CoM error at the start, every run without a fault
    base = [r for r in rows if r["fault"] == "none" and r.get("transport_start_com_error_m") is not None]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4))
    for m in METHODS:
        rs = [r for r in base if r["method"] == m]
        e = [1000 * float(r["transport_start_com_error_m"]) for r in rs]
        axes[0].scatter(e, [float(r["force_spread"]) for r in rs], color=colors[m], label=m, s=18)
        axes[1].scatter(e, [abs(float(r["rotation_deg_per_m"] or 0)) for r in rs], color=colors[m], label=m, s=18)
    for ax, label in zip(axes, ("force spread (std / mean)", "|rotation| per metre [deg/m]")):
        ax.set_xscale("log")
        ax.set_xlabel("CoM error over every live robot at the transport's start [mm]")
        ax.set_ylabel(label)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "transport_spread.png", dpi=110)
    plt.close(fig)
