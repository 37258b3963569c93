#!/usr/bin/env python3
"""Simulator benchmark (a script, not a test): figures are printed, never asserted. ``make bench-sim``.

For 10, 50, 100 and 200 robots (the launcher's defaults: cross, scaled up until they fit, cluster placement, full
sensors, lockstep, ``--no-record``):
1. the pure tick: physics, proximity rays, range-and-bearing and ground-truth metrics in one process, no ROS;
2. the real graph through ``swarm-launch``, with its default agent layout (one process per core, the lockstep traffic
   in bundles), the same on per-robot topics (``--transport topics``) and with one process per robot
   (``--agents-per-process 1``): the simulator's own ticks per wall second from tick 0 (start-up excluded);
3. the messaging floor of the same design and layout (scripts/bench_bare.py: the same topics, types, QoS, executor and
   processes with trivial nodes, as many range-and-bearing readings per message as the real run had on average).
Median and range of repeated runs; this machine (2 cores) is shared, so single runs are noisy.

Usage: scripts/bench_sim.py [--robots 10 50 100 200] [--repeats 3] [--layouts default per-robot] [--markdown]
       [--quick]
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from oddrugs_planner import grasp
from swarm_bringup import dds, launch
from swarm_core import run as run_contract
from swarm_core.payload import preset
from swarm_sim.placement import initial_poses
from swarm_sim.world import World

HERE = Path(__file__).resolve().parent
SECONDS = {10: 40.0, 50: 20.0, 100: 15.0, 200: 10.0}     # simulated seconds per run (longer for the fast sizes)
TARGET = {10: 30.0, 50: 5.0, 100: 2.0, 200: 1.0}          # real-time factor targets (issue #15)


def payload_for(n: int):
    base = preset("cross")
    scale = 1.0 if n <= grasp.fit_count(base.vertices, count=grasp.candidates_for(n)) else \
        grasp.scale_to_fit(base.vertices, n)
    return preset("cross", scale=scale)


def pure_tick_ms(n: int, ticks: int = 50, repeats: int = 3) -> float:
    p = payload_for(n)
    names = run_contract.robot_names(n)
    out = []
    for r in range(repeats):
        w = World(p, names, initial_poses(p, n, "cluster", r))
        rng = np.random.default_rng(r)
        t0 = time.perf_counter()
        for _ in range(ticks):
            w.sense()
            w.state()
            w.step({x: (rng.uniform(0, 0.1), rng.uniform(-1, 1)) for x in names})
        out.append((time.perf_counter() - t0) / ticks * 1000)
    return statistics.median(out)


def per_process(n: int, layout: str) -> int:
    opts = argparse.Namespace(agents_per_process="1" if layout == "per-robot" else "auto", robots=n)
    return launch.agents_per_process(opts)


def real(n: int, seconds: float, layout: str, extra=()) -> dict | None:
    """One run through the launcher; the simulator's report (ticks/s from tick 0, readings per message, late
    ticks in realtime mode)."""
    with tempfile.TemporaryDirectory() as d:
        report = Path(d) / "report.json"
        params = Path(d) / "bench.yaml"
        params.write_text(f"swarm_sim:\n  ros__parameters:\n    report_file: {report}\n")
        cmd = [sys.executable, "-m", "swarm_bringup.launch", "--robots", str(n), "--shape", "cross",
               "--duration", str(seconds), "--no-record", "--quiet", "--params", str(params),
               "--runs-dir", d, "--startup-timeout", "600"]
        if layout == "per-robot":
            cmd += ["--agents-per-process", "1"]
        elif layout == "topics":         # the default layout on per-robot topics instead of bundles
            cmd += ["--transport", "topics"]
        cmd += list(extra)
        try:
            subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=1800)
            r = json.loads(report.read_text())
        except (subprocess.TimeoutExpired, OSError, ValueError):
            return None
        return r if not r.get("failed") else None


def floor(n: int, seconds: float, layout: str, readings: int, domain: int) -> dict | None:
    """The messaging floor with the same layout and readings (scripts/bench_bare.py)."""
    k = per_process(n, layout)
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    env.update(dds.environment(-(-n // k) + 1, "LOCALHOST", Path(tempfile.gettempdir()) / f"bench-dds-{os.getpid()}"))
    script = str(HERE / "bench_bare.py")
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
        report = f.name
    sim = subprocess.Popen([sys.executable, script, "sim", str(n), str(int(round(seconds * 10))), str(readings),
                            report], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    names = run_contract.robot_names(n)
    agents = [subprocess.Popen([sys.executable, script, "agent", ",".join(names[i:i + k])], env=env,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for i in range(0, n, k)]
    try:
        if sim.wait(1800) != 0:
            return None
        with open(report) as f:
            return json.load(f)
    except (subprocess.TimeoutExpired, OSError, ValueError):
        sim.kill()
        return None
    finally:
        for a in agents:
            a.send_signal(2)
        for a in agents:
            try:
                a.wait(20)
            except subprocess.TimeoutExpired:
                a.kill()
        os.unlink(report)


def realtime_limit(sizes, seconds: float) -> list:
    """Realtime mode at 1x, the launcher's defaults: (robots, late ticks, ticks) for growing swarms, up to the first
    that falls behind the wall clock."""
    out = []
    for n in sizes:
        r = real(n, seconds, "default", ["--mode", "realtime"])
        late = r["late_ticks"] if r else None
        out.append((n, late, r["ticks"] if r else None))
        print(f"  realtime 1x, {n} robots: {late if late is not None else 'failed'} late ticks of "
              f"{r['ticks'] if r else '?'}", flush=True)
        if late is None or late > 0:
            break
    return out


def summary(values: list) -> tuple[float, str]:
    if not values:
        return float("nan"), "[failed]"
    return statistics.median(values), f"[{min(values):.0f}-{max(values):.0f}]"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--robots", type=int, nargs="*", default=[10, 50, 100, 200])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--layouts", nargs="+", default=["default", "topics", "per-robot"],
                    choices=("default", "topics", "per-robot"),
                    help="default: the launcher's (one agent process per core, bundles); topics: the same on "
                         "per-robot topics (--transport topics); per-robot: one agent process per robot")
    ap.add_argument("--seconds", type=float, help="simulated seconds per run (default: 40 s at 10 robots to 10 s "
                                                  "at 200)")
    ap.add_argument("--quick", action="store_true", help="1 repeat, 10 robots, default layout")
    ap.add_argument("--realtime", type=int, nargs="*", default=[10, 20, 30, 40, 50, 70, 100], metavar="N",
                    help="swarm sizes tried in realtime mode at 1x, up to the first with a late tick (none: skip)")
    ap.add_argument("--markdown", action="store_true", help="also print the table as Markdown (for the README)")
    opts = ap.parse_args()
    if opts.quick:
        opts.robots, opts.repeats, opts.layouts = [10], 1, ["default"]
    rows = []
    domain = 40 + os.getpid() % 40
    for n in opts.robots:
        pure = pure_tick_ms(n)
        print(f"{n} robots ({payload_for(n).name}): pure tick {pure:.2f} ms = at most {1000 / pure:.0f} ticks/s",
              flush=True)
        seconds = opts.seconds or SECONDS.get(n, 10.0)
        for layout in opts.layouts:
            runs = [r for r in (real(n, seconds, layout) for _ in range(opts.repeats)) if r]
            tps = [r["ticks_per_s"] for r in runs]
            readings = round(statistics.mean(r["rab_readings_per_robot"] for r in runs)) if runs else n
            floors = []
            for _ in range(opts.repeats):
                domain = domain % 100 + 1
                f = floor(n, seconds, layout, readings, domain)
                if f:
                    floors.append(f["ticks_per_s"])
            (rm, rr), (fm, fr) = summary(tps), summary(floors)
            k = per_process(n, layout)
            if runs:        # where the simulator's wall time per tick went (medians over the runs) [ms]
                parts = {p: statistics.median(r["sim_cpu_s"][p] / r["ticks"] * 1000 for r in runs)
                         for p in ("physics_sensors", "publish", "wait")}
                print(f"  per tick: physics and sensors {parts['physics_sensors']:.1f} ms, encoding and publishing "
                      f"{parts['publish']:.1f} ms, waiting for the agents {parts['wait']:.1f} ms", flush=True)
            rows.append((n, layout, k, rm, rr, fm, fr, readings, pure))
            print(f"  agents {k} per process ({layout}): real {rm:.1f} ticks/s {rr} = {rm / 10:.2f}x real time "
                  f"({len(tps)}/{opts.repeats} runs); floor {fm:.1f} {fr} ({len(floors)}/{opts.repeats}); real/floor "
                  f"{rm / fm:.0%}; {readings} RAB readings per message", flush=True)
    limits = realtime_limit(opts.realtime, 30.0) if opts.realtime else []
    held = [n for n, late, _ in limits if late == 0]
    if limits:
        print(f"realtime mode holds 1x with no late tick up to {max(held) if held else 'none'} of the sizes tried "
              f"({', '.join(str(n) for n, _, _ in limits)})")
    if opts.markdown:
        print("\n| robots | agent processes | real nodes: ticks/s, median [range] | real-time factor (target) | "
              "messaging floor: ticks/s | real / floor | pure tick |")
        print("|---|---|---|---|---|---|---|")
        for n, layout, k, rm, rr, fm, fr, _, pure in rows:
            procs = -(-n // k)
            what = {"default": f"{procs} x {k}, bundles (default)", "topics": f"{procs} x {k}, per-robot topics"}.get(
                layout, f"{procs} x 1")
            print(f"| {n} | {what} | {rm:.1f} {rr} | {rm / 10:.2f}x ({TARGET.get(n, 0):g}x) | {fm:.1f} {fr} | "
                  f"{rm / fm:.0%} | {pure:.1f} ms |")


if __name__ == "__main__":
    main()
