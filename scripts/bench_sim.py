#!/usr/bin/env python3
"""Simulator benchmark (a script, not a test): figures are printed, never asserted.

1. The pure cost of one tick (physics, proximity rays, range-and-bearing, ground-truth metrics) for 3, 10, 50 robots.
2. Lockstep speed on the real graph: the simulator node and the real agent nodes over DDS, one OS process per agent
   (and, for comparison, all agents in one process), EventsExecutor and SingleThreadedExecutor.
3. The messaging floor measured at the same time (scripts/bench_bare.py): the same topics, QoS and executor with
   trivial nodes (no physics, sensors or controller): the speed no simulator with this topic design can exceed here.
Medians over repeated runs; this machine (2 cores) is shared, so single runs are noisy.

Usage: scripts/bench_sim.py [--quick] [--robots 3 10 50] [--repeats 3] [--seconds 20] [--markdown]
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

import numpy as np

from swarm_core.payload import preset
from swarm_sim.placement import initial_poses
from swarm_sim.world import World


def pure_tick_ms(n: int, ticks: int = 100, repeats: int = 5) -> float:
    p = preset("cross")
    names = [f"fb{i}" for i in range(n)]
    out = []
    for r in range(repeats):
        w = World(p, names, initial_poses(p, n, "ring" if n <= 20 else "cluster", r))
        rng = np.random.default_rng(r)
        t0 = time.perf_counter()
        for _ in range(ticks):
            w.sense()
            w.state()
            w.step({x: (rng.uniform(0, 0.1), rng.uniform(-1, 1)) for x in names})
        out.append((time.perf_counter() - t0) / ticks * 1000)
    return statistics.median(out)


def lockstep(n: int, seconds: float, executor: str, per_process: int, domain: int) -> dict | None:
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    names = [f"fb{i}" for i in range(n)]
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
        report = f.name
    # the simulator first: in LOCALHOST discovery only the first 32 participants of a machine are announced to, so the
    # one every agent must find has to be among them (agents need not find each other)
    sim = subprocess.Popen([sys.executable, "-m", "swarm_sim.node", "--ros-args", "-p", f"num_robots:={n}",
                            "-p", f"duration:={float(seconds)}", "-p", f"executor:={executor}",
                            "-p", "payload_shape:=cross", "-p", "startup_timeout:=120.0",
                            "-p", f"report_file:={report}"],
                           env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.0)
    agents = []
    for i in range(0, n, per_process):
        group = names[i:i + per_process]
        cmd = [sys.executable, "-m", "swarm_agent.node", "--executor", executor]
        cmd += ["--robots", ",".join(group), "--ros-args"] if per_process > 1 else ["--ros-args", "-r", f"__ns:=/{group[0]}"]
        cmd += ["-p", f"swarm_size:={n}", "-p", "use_sim_time:=true"]
        agents.append(subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    return _finish(sim, agents, report)


def _finish(sim, agents, report) -> dict | None:
    try:
        if sim.wait(900) != 0:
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
                a.wait(10)
            except subprocess.TimeoutExpired:
                a.kill()
        os.unlink(report)


def bare(n: int, seconds: float, domain: int, variant: tuple = ()) -> dict | None:
    """The messaging floor (scripts/bench_bare.py): the same topics and QoS with trivial nodes; ``variant``:
    ("--no-data",), ("--no-clock",) or both, to price those messages."""
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bench_bare.py")
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
        report = f.name
    sim = subprocess.Popen([sys.executable, script, "sim", str(n), str(int(round(seconds * 10))), report,
                            *[v for v in variant if v == "--no-data"]],
                           env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.0)
    agents = [subprocess.Popen([sys.executable, script, "agent", f"fb{i}", *variant], env=env,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for i in range(n)]
    return _finish(sim, agents, report)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--robots", type=int, nargs="+", default=[3, 10, 50])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--seconds", type=float, default=20.0, help="simulated seconds per lockstep run")
    ap.add_argument("--quick", action="store_true", help="1 repeat, 3 and 10 robots, no single-executor runs")
    ap.add_argument("--markdown", action="store_true", help="print the table as Markdown (for the README)")
    opts = ap.parse_args()
    if opts.quick:
        opts.robots, opts.repeats = [3, 10], 1
    print("pure tick (physics + rays + RAB + metrics), median of 5 x 100 ticks:")
    for n in opts.robots:
        print(f"  {n:3d} robots: {pure_tick_ms(n):.2f} ms per tick")
    # (what runs, agent layout): the real nodes with an executor, or the messaging floor and its variants
    configs = [("floor", "per robot"), ("events", "per robot"), ("events", "one")]
    if not opts.quick:
        configs += [("single", "per robot"), ("floor --no-clock", "per robot"), ("floor --no-data", "per robot"),
                    ("floor --no-data --no-clock", "per robot")]
    labels = {"floor": "messaging floor: the same topics, trivial nodes",
              "floor --no-clock": "floor, agents without use_sim_time (no /clock to them)",
              "floor --no-data": "floor without rab_data (cmd_vel only)",
              "floor --no-data --no-clock": "floor without rab_data and /clock to agents",
              "events": "real nodes, EventsExecutor", "single": "real nodes, SingleThreadedExecutor"}
    rows = []
    domain = 40 + os.getpid() % 40
    for n in opts.robots:
        for kind, layout in configs:
            if n > 10 and kind not in ("floor", "events"):
                continue            # 50 processes take 15-30 s to discover each other: only the main rows there
            per = 1 if layout == "per robot" else n
            runs = []
            for _ in range(opts.repeats):
                domain = domain % 100 + 1
                r = bare(n, opts.seconds, domain, tuple(kind.split()[1:])) if kind.startswith("floor") else \
                    lockstep(n, opts.seconds, kind, per, domain)
                if r:
                    runs.append(r["ticks_per_s"])
            med = statistics.median(runs) if runs else float("nan")
            rng = f"[{min(runs):.0f}-{max(runs):.0f}]" if runs else "[failed]"
            rows.append((n, kind, layout, med, rng))
            print(f"  lockstep {n:3d} robots, {labels[kind]}, agent processes: {layout}: "
                  f"{med:.0f} ticks/s {rng} = {med / 10:.1f}x real time ({len(runs)}/{opts.repeats} runs)",
                  flush=True)
    if opts.markdown:
        print("\n| robots | what runs | agent processes | ticks/s, median [min-max] | real-time factor |")
        print("|---|---|---|---|---|")
        for n, kind, layout, med, rng in rows:
            print(f"| {n} | {labels[kind]} | {'one per robot' if layout == 'per robot' else 'one for all'} | "
                  f"{med:.0f} {rng} | {med / 10:.1f}x |")


if __name__ == "__main__":
    main()
