"""Generated user cases (tests/scenarios.py) checked by invariants that hold for any case: a seeded handful here,
many with ``make fuzz N=...`` (SWARM_FUZZ_CASES=N), where pytest lists each failing case by its seed."""
import json
import os
import subprocess
import sys

import pytest

import scenarios

FUZZ = int(os.environ.get("SWARM_FUZZ_CASES", "0"))
FUZZ_AS = os.environ.get("SWARM_FUZZ_AS") or None   # make fuzz AS=METHOD: every case run with that method instead
FIXED = [3, 7, 11, 20, 26, 41, 115, 131]   # the seeded handful of `make test`: the fuzzer's finds (115, 131:
# hybrid robots left out of contact on a full corner, or re-planning for ever; make fuzz N=200, 2026-12-21)


AS_OTHER = [(60, "potential-refine"), (71, "potential-refine")]   # hybrid cases run with another method: a robot
# left outside, turning back at each end of a packed face (detour_reversals, docs/controller.md; 2026-12-21)


def _check(seed, method=None):
    case = scenarios.generate(seed)
    if method:
        case.method = method
    out, truths = scenarios.run_offline(case)
    problems = scenarios.check_offline(case, out, truths)
    assert not problems, case.describe() + "\n" + "\n".join(problems)


@pytest.mark.parametrize("seed", FIXED)
def test_generated_case_keeps_every_invariant(seed):
    _check(seed)


@pytest.mark.parametrize("seed,method", AS_OTHER)
def test_generated_case_keeps_every_invariant_with_another_method(seed, method):
    _check(seed, method)


@pytest.mark.parametrize("given, passed", [({}, ""), ({"AS": "hybrid"}, "hybrid")])
def test_make_fuzz_runs_each_case_with_its_own_method_unless_AS_is_given(given, passed):
    """``make fuzz N=200`` without AS: make's built-in AS (the assembler, "as") must not reach the fuzzer, which
    failed all 200 cases with "AS=as: not a method"."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    env = {k: v for k, v in os.environ.items() if not k.startswith("MAKE") and k != "AS"}
    args = ["make", "-n", "-s", "fuzz", "N=1", *(f"{k}={v}" for k, v in given.items())]
    out = subprocess.run(args, cwd=root, env=env, capture_output=True, text=True, timeout=60).stdout
    line = next(x for x in out.splitlines() if "SWARM_FUZZ_CASES=1" in x)
    assert f"SWARM_FUZZ_AS={passed} " in line


@pytest.mark.skipif(not FUZZ, reason="make fuzz N=... (SWARM_FUZZ_CASES) runs many generated cases")
@pytest.mark.parametrize("seed", range(FUZZ))
def test_fuzz(seed):
    if FUZZ_AS is not None and FUZZ_AS not in scenarios.METHODS:
        pytest.fail(f"AS={FUZZ_AS}: not a method; choose one of {', '.join(scenarios.METHODS)}")
    _check(seed, FUZZ_AS)


def test_the_generator_draws_what_users_bring():
    """Across 60 seeds: convex and non-convex outlines, CoMs off the frame's origin, every method, faults, swarm
    sizes from 1 up, parameter files; every payload valid and the swarm fits."""
    from oddrugs_planner import grasp
    cases = [scenarios.generate(s) for s in range(60)]
    assert {c.kind for c in cases} == {"convex", "star", "L", "two discs", "rectangle"}
    assert {c.method for c in cases} == set(scenarios.METHODS)
    assert min(abs(c.payload.com).max() for c in cases) > 0.0 and sum(c.fault is not None for c in cases) >= 5
    assert min(c.robots for c in cases) == 1 and max(c.robots for c in cases) >= 8
    assert all(c.robots <= grasp.fit_count(c.payload.vertices) for c in cases)
    assert sum(bool(c.agent_params) for c in cases) >= 10


@pytest.mark.slow
@pytest.mark.parametrize("seed", [5, 12])
def test_generated_case_over_dds(tmp_path, seed):
    """The case as a user runs it: its payload file and parameter file through swarm-launch; the bag's every
    /swarm/state keeps the invariants and the exit status is the one its summary implies."""
    from helpers import env_for, fresh_domain
    from swarm_bags.bag import load_run
    case = scenarios.generate(seed, max_robots=6, durations=(20.0,))
    pf, qf = scenarios.write_files(case, tmp_path)
    domain, bag = fresh_domain(), tmp_path / "run.mcap"
    argv = [sys.executable, "-m", "swarm_bringup.launch", "--domain-id", domain, "--quiet", "--payload", str(pf),
            "--params", str(qf), "-n", str(case.robots), "--method", case.method, "--duration", str(case.duration),
            "--seed", str(seed), "--record", str(bag)] + (["--fault", case.fault] if case.fault else [])
    proc = subprocess.run(argv, env=env_for(domain), capture_output=True, text=True, timeout=300)
    assert proc.returncode in (0, 1), case.describe() + "\n" + proc.stdout + proc.stderr
    summary = json.loads(bag.with_name("run.summary.json").read_text())
    assert proc.returncode == (0 if summary["final_viable"] else 1), summary
    assert summary["complete"] and not summary["payload_moved"], (
        {k: summary[k] for k in ("end_reason", "tick_gaps", "tick_repeats", "missing_end_ticks", "payload_moved",
                                 "failed_robots", "events")}, proc.stdout[-2000:])
    problems = scenarios.check_states(case, load_run(bag, keep_states=True).states)
    assert not problems, case.describe() + "\n" + "\n".join(problems)
