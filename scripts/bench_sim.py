#!/usr/bin/env python3
"""Simulator benchmark (a script, not a test): figures are printed, never asserted. ``make bench-sim``.

For 10, 50, 100, 200 and 500 robots (the launcher's defaults: cross, scaled up until they fit, cluster placement,
potential method, full sensors, lockstep):
1. the pure offline loop (swarm_studies.offline: the same world and controllers in one process, no ROS): ticks/s;
2. the real graph through ``swarm-launch`` with its defaults (one agent process per core, the lockstep traffic in
   bundles), recording off (``--no-record``) and on (``--record``): the simulator's own ticks per wall second from
   tick 0 (start-up excluded), its stalls (waits that ran out the resend period), and the CPU per tick of every
   process of the run from tick 0 to the end (read from /proc twice a second, interpolated to those instants);
   ``--layouts topics per-robot`` add the per-robot topics and one process per robot;
3. the messaging floor of the same layout (scripts/bench_bare.py: the same topics, types, QoS, executor, bundles and
   processes with trivial nodes, as many range-and-bearing readings per message as the real run had on average).
Median and range of repeated runs; this machine (2 cores) is shared, so single runs are noisy.

Usage: scripts/bench_sim.py [--robots 10 50 100 200 500] [--repeats 3] [--layouts default topics per-robot]
       [--markdown] [--quick]
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

from oddrugs_planner import grasp
from swarm_bringup import dds, launch
from swarm_core import run as run_contract
from swarm_core.payload import preset
from swarm_studies import offline

HERE = Path(__file__).resolve().parent
SECONDS = {10: 40.0, 50: 20.0, 100: 15.0, 200: 10.0, 500: 4.0}    # simulated seconds per run
TARGET = {10: 30.0, 50: 8.0, 100: 4.0, 200: 2.0, 500: 0.5}         # real-time factor targets (issue #26)
CLK = os.sysconf("SC_CLK_TCK")


def payload_for(n: int):
    base = preset("cross")
    scale = grasp.auto_scale(base.vertices, n)           # as swarm-launch --scale auto
    return preset("cross", scale=scale)


def pure_ticks_per_s(n: int, seconds: float, repeats: int = 3) -> float:
    """The offline closed loop of the launcher's default run (potential method, cluster start): ticks per second."""
    p = payload_for(n)
    out = []
    for r in range(repeats):
        t0 = time.perf_counter()
        run = offline.run(p, n, seconds, placement="cluster", seed=r)
        out.append(len(run.t) / (time.perf_counter() - t0))
    return statistics.median(out)


class CpuSampler:
    """CPU time (user + system) of a process and all its descendants, read from /proc twice a second."""

    def __init__(self, root: int, period: float = 0.5):
        self.root, self.period, self.samples, self._stop = root, period, [], threading.Event()
        self._pids: dict = {}                       # pid -> label
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    @staticmethod
    def _stat(pid):
        try:
            with open(f"/proc/{pid}/stat") as f:
                r = f.read().rsplit(")", 1)[1].split()
            return int(r[1]), (int(r[11]) + int(r[12])) / CLK
        except (OSError, IndexError, ValueError):
            return None

    def _scan(self):
        parent = {}
        for d in os.listdir("/proc"):
            if d.isdigit() and (st := self._stat(d)):
                parent[int(d)] = st[0]
        for pid in parent:
            q, seen = pid, 0
            while q in parent and q != self.root and seen < 20:
                q, seen = parent[q], seen + 1
            if q == self.root and pid not in self._pids:
                try:
                    with open(f"/proc/{pid}/cmdline") as f:
                        cmd = f.read().replace("\0", " ")
                except OSError:
                    continue
                self._pids[pid] = label(cmd)

    def _run(self):
        k = 0
        while not self._stop.is_set():
            if k % 4 == 0:
                self._scan()
            snap = {pid: c for pid in list(self._pids) if (st := self._stat(pid)) for c in [st[1]]}
            self.samples.append((time.time(), snap))
            k += 1
            self._stop.wait(self.period)

    def stop(self):
        self._stop.set()
        self.thread.join(5)

    def between(self, t0: float, t1: float) -> dict:
        """{label: CPU seconds between t0 and t1} (labels of several processes: a list), interpolated."""
        def at(pid, t):
            pts = [(ts, snap[pid]) for ts, snap in self.samples if pid in snap]
            if not pts:
                return None
            if t <= pts[0][0]:
                return pts[0][1]
            for (ta, ca), (tb, cb) in zip(pts, pts[1:]):
                if ta <= t <= tb:
                    return ca + (cb - ca) * (t - ta) / max(tb - ta, 1e-9)
            return pts[-1][1]
        out: dict = {}
        for pid, name in self._pids.items():
            a, b = at(pid, t0), at(pid, t1)
            if a is not None and b is not None:
                out.setdefault(name, []).append(b - a)
        return out


def label(cmd: str) -> str:
    for key, name in (("swarm_sim", "sim"), ("swarm_agent", "agents"), ("oddrugs_planner", "planner"),
                      ("swarm_bags", "recorder"), ("swarm_bringup.launch", "launcher")):
        if key in cmd:
            return name
    return "other"


def per_process(n: int, layout: str) -> int:
    opts = argparse.Namespace(agents_per_process="1" if layout == "per-robot" else "auto", robots=n)
    return launch.agents_per_process(opts)


def real(n: int, seconds: float, layout: str, extra=(), record: bool = False) -> dict | None:
    """One run through the launcher: the simulator's report (ticks/s from tick 0, readings per message, stalls, late
    ticks in realtime mode) and ``cpu_ms``: {process kind: [CPU ms per tick of each such process]} over the ticks."""
    with tempfile.TemporaryDirectory() as d:
        report = Path(d) / "report.json"
        params = Path(d) / "bench.yaml"
        params.write_text(f"swarm_sim:\n  ros__parameters:\n    report_file: {report}\n")
        cmd = [sys.executable, "-m", "swarm_bringup.launch", "--robots", str(n), "--shape", "cross",
               "--duration", str(seconds), "--quiet", "--params", str(params),
               "--runs-dir", d, "--startup-timeout", "600"]
        cmd += ["--record", str(Path(d) / "bench.mcap")] if record else ["--no-record"]
        if layout == "per-robot":
            cmd += ["--agents-per-process", "1"]
        elif layout == "topics":         # the default layout on per-robot topics instead of bundles
            cmd += ["--transport", "topics"]
        cmd += list(extra)
        try:
            proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            cpu = CpuSampler(proc.pid)
            try:
                proc.wait(timeout=1800)
            finally:
                cpu.stop()
            r = json.loads(report.read_text())
        except (subprocess.TimeoutExpired, OSError, ValueError):
            return None
        if r.get("failed"):
            return None
        r["cpu_ms"] = {k: sorted(v * 1000 / max(1, r["ticks"]) for v in vs)
                       for k, vs in cpu.between(r["tick0_epoch"], r["end_epoch"]).items()}
        return r


def floor(n: int, seconds: float, layout: str, readings: int, domain: int) -> dict | None:
    """The messaging floor with the same layout and readings (scripts/bench_bare.py)."""
    k = per_process(n, layout)
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    env.update(dds.environment(-(-n // k) + 1, "LOCALHOST", Path(tempfile.gettempdir()) / f"bench-dds-{os.getpid()}",
                               robots=n if layout == "default" and k > 1 else 0))     # as the launcher's
    script = str(HERE / "bench_bare.py")
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
        report = f.name
    names = run_contract.robot_names(n)
    chunks = [names[i:i + k] for i in range(0, n, k)]
    bundled = layout == "default" and k > 1          # the launcher's default: bundles (swarm_core.bundles)
    groups = [f"g{j}" for j in range(len(chunks))] if bundled else [None] * len(chunks)
    sim = subprocess.Popen([sys.executable, script, "sim", str(n), str(int(round(seconds * 10))), str(readings),
                            report] + ([f"{g}={','.join(c)}" for g, c in zip(groups, chunks)] if bundled else []),
                           env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    agents = [subprocess.Popen([sys.executable, script, "agent", ",".join(c)] + ([g] if g else []), env=env,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for c, g in zip(chunks, groups)]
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


def sections(runs: list) -> str:
    """Where the simulator's lockstep tick went (its report: wall ms per tick, median over the runs): the physics
    and the readings, publishing the readings, the ground truth (/swarm/state, built while the agents work) and the
    wait for the answers."""
    if not runs:
        return "no sections"
    keys = ("physics_sensors", "publish", "state", "wait")
    ms = {k: statistics.median(r["sim_cpu_s"].get(k, float("nan")) * 1000 / max(1, r["ticks"]) for r in runs)
          for k in keys}
    return "simulator tick ms: " + ", ".join(f"{k} {v:.2f}" for k, v in ms.items())


def summary(values: list) -> tuple[float, str]:
    if not values:
        return float("nan"), "[failed]"
    return statistics.median(values), f"[{min(values):.0f}-{max(values):.0f}]"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--robots", type=int, nargs="*", default=[10, 50, 100, 200, 500])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--layouts", nargs="+", default=["default"], choices=("default", "topics", "per-robot"),
                    help="default: the launcher's (one agent process per core, bundles); topics: the same on "
                         "per-robot topics (--transport topics); per-robot: one agent process per robot")
    ap.add_argument("--seconds", type=float, help="simulated seconds per run (default: 40 s at 10 robots to 4 s "
                                                  "at 500)")
    ap.add_argument("--quick", action="store_true", help="1 repeat, 10 robots, default layout")
    ap.add_argument("--no-record-on", action="store_true", help="skip the runs with recording on")
    ap.add_argument("--realtime", type=int, nargs="*", default=[], metavar="N",
                    help="swarm sizes tried in realtime mode at 1x, up to the first with a late tick (default: none)")
    ap.add_argument("--markdown", action="store_true", help="also print the table as Markdown (for the README)")
    opts = ap.parse_args()
    if opts.quick:
        opts.robots, opts.repeats, opts.layouts = [10], 1, ["default"]
    rows = []
    domain = 40 + os.getpid() % 40
    for n in opts.robots:
        seconds = opts.seconds or SECONDS.get(n, 10.0)
        pure = pure_ticks_per_s(n, seconds, opts.repeats)
        print(f"{n} robots ({payload_for(n).name}): pure offline loop {pure:.1f} ticks/s", flush=True)
        for layout in opts.layouts:
            k = per_process(n, layout)
            got = {}
            for rec in ((False,) if opts.no_record_on else (False, True)):
                runs = [r for r in (real(n, seconds, layout, record=rec) for _ in range(opts.repeats)) if r]
                got[rec] = runs
                tps = [r["ticks_per_s"] for r in runs]
                m, rr = summary(tps)
                cpu = {kind: statistics.median(sum(r["cpu_ms"].get(kind, [0.0])) / max(1, len(r["cpu_ms"].get(
                    kind, [0.0]))) for r in runs) for kind in ("sim", "agents", "recorder", "launcher")} if runs else {}
                stalls = sum(r.get("resends", 0) for r in runs)
                print(f"  {layout}, recording {'on ' if rec else 'off'}: {m:.1f} ticks/s {rr} = {m / 10:.2f}x real "
                      f"time ({len(tps)}/{opts.repeats} runs), {m / pure:.0%} of the pure loop; stalls {stalls}; CPU "
                      f"ms/tick: " + ", ".join(f"{kind} {v:.2f}" + (" each" if kind == "agents" else "")
                                              for kind, v in cpu.items() if v) + "; " + sections(runs), flush=True)
            runs = got[False]
            readings = round(statistics.mean(r["rab_readings_per_robot"] for r in runs)) if runs else n
            floors = []
            for _ in range(opts.repeats):
                domain = domain % 100 + 1
                f = floor(n, seconds, layout, readings, domain)
                if f:
                    floors.append(f["ticks_per_s"])
            fm, fr = summary(floors)
            print(f"  {layout}: messaging floor {fm:.1f} ticks/s {fr} ({len(floors)}/{opts.repeats}); "
                  f"{readings} RAB readings per message", flush=True)
            off, on = summary([r["ticks_per_s"] for r in got[False]]), summary([r["ticks_per_s"] for r in
                                                                               got.get(True, [])])
            cpu = {kind: statistics.median(statistics.mean(r["cpu_ms"].get(kind, [0.0])) for r in runs)
                   for kind in ("sim", "agents")} if runs else {"sim": float("nan"), "agents": float("nan")}
            rows.append((n, layout, k, pure, off, on, fm, fr, cpu, sum(r.get("resends", 0) for r in runs)))
    limits = realtime_limit(opts.realtime, 30.0) if opts.realtime else []
    held = [n for n, late, _ in limits if late == 0]
    if limits:
        print(f"realtime mode holds 1x with no late tick up to {max(held) if held else 'none'} of the sizes tried "
              f"({', '.join(str(n) for n, _, _ in limits)})")
    if opts.markdown:
        print("\n| robots | agent processes | pure offline loop: ticks/s | graph, recording off: ticks/s [range] | "
              "graph, recording on | graph / pure | real-time factor (target) | bundle floor: ticks/s | CPU per "
              "tick: simulator, each agent process | stalls |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for n, layout, k, pure, (om, orr), (nm, nr), fm, fr, cpu, stalls in rows:
            procs = -(-n // k)
            what = {"default": f"{procs} x {k}, bundles", "topics": f"{procs} x {k}, per-robot topics"}.get(
                layout, f"{procs} x 1")
            print(f"| {n} | {what} | {pure:.1f} | {om:.1f} {orr} | {nm:.1f} {nr} | {om / pure:.0%} | {om / 10:.2f}x "
                  f"({TARGET.get(n, 0):g}x) | {fm:.0f} {fr} | {cpu['sim']:.1f} ms, {cpu['agents']:.1f} ms | "
                  f"{stalls} |")


if __name__ == "__main__":
    main()
