"""The simulator node over DDS: lockstep with a fake agent process, a silent agent marked failed, bad parameters."""
import re
import subprocess
import sys
from pathlib import Path

import pytest

from helpers import env_for, fresh_domain, stop

pytestmark = pytest.mark.slow
FAKE = str(Path(__file__).parent / "fake_agent.py")


@pytest.mark.parametrize("raw_io", ["true", "false"])   # serialized CDR (default) or rclpy messages: same wire
def test_lockstep_with_fake_agents_and_a_silent_one(raw_io):
    domain = fresh_domain()
    agent = subprocess.Popen([sys.executable, FAKE, "fb0", "fb1:15"], env=env_for(domain), stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True)
    try:
        sim = subprocess.run(
            [sys.executable, "-m", "swarm_sim.node", "--ros-args", "-p", "num_robots:=2", "-p", "duration:=4.0",
             "-p", "payload_shape:=square", "-p", "placement:=ring", "-p", "agent_timeout:=1.5",
             "-p", "startup_timeout:=30.0", "-p", f"raw_io:={raw_io}"],
            env=env_for(domain), capture_output=True, text=True, timeout=120)
    finally:
        out = stop(agent)
    log = sim.stdout + sim.stderr
    assert sim.returncode == 0, log
    assert re.search(r"robot fb1 failed: no answer to tick 15", log), log
    ticks = {m[0]: list(map(int, m[1:])) for m in (ln.split()[1:] for ln in out.splitlines() if ln.startswith("TICKS"))}
    first, last, count, consecutive = ticks["fb0"]
    assert first == 0 and consecutive == 1            # every tick answered in order: the sim waited for each
    assert last == 40 and count == 41                 # ticks 0..40 (4 s at 10 Hz); not held up by the silent robot
    assert ticks["fb1"][1] == 14                      # fb1 answered ticks 0..14, then went silent
    state = next(ln for ln in out.splitlines() if ln.startswith("STATE"))
    assert "failed=[False, True]" in state and "tick=40" in state


def _sim_with_fake(domain, fake_args, *params, timeout=120):
    agent = subprocess.Popen([sys.executable, FAKE, *fake_args], env=env_for(domain), stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True)
    try:
        cmd = [sys.executable, "-m", "swarm_sim.node", "--ros-args", "-p", "startup_timeout:=30.0"]
        for p in params:
            cmd += ["-p", p]
        sim = subprocess.run(cmd, env=env_for(domain), capture_output=True, text=True, timeout=timeout)
    finally:
        out = stop(agent)
    ticks = {m[0]: list(map(int, m[1:])) for m in (ln.split()[1:] for ln in out.splitlines() if ln.startswith("TICKS"))}
    state = next((ln for ln in out.splitlines() if ln.startswith("STATE")), "")
    return sim, ticks, state


def test_an_external_robot_answers_lockstep_with_a_foreign_cmd_vel():
    """fb1 is driven by a foreign controller (TwistStamped on cmd_vel, as a nav stack on use_sim_time would stamp
    it): the simulator waits for it every tick like for fb0's agent (Actuation), and neither is failed."""
    sim, ticks, state = _sim_with_fake(fresh_domain(), ["fb0", "fb1+cmd"], "robot_names:=[fb0, fb1]", "duration:=3.0",
                                       "payload_shape:=square", "placement:=ring", "external:=[fb1]")
    assert sim.returncode == 0, sim.stdout + sim.stderr
    for name in ("fb0", "fb1"):
        first, last, count, consecutive = ticks[name]
        assert (first, last, count, consecutive) == (0, 30, 31, 1), (name, ticks[name])
    assert "failed=[False, False]" in state and "tick=30" in state


def test_realtime_mode_takes_cmd_vel_for_any_robot():
    """Teleop in realtime mode: a TwistStamped on /fb0/cmd_vel drives fb0 (no agent, no external list)."""
    sim, _, state = _sim_with_fake(fresh_domain(), ["fb0+cmd"], "num_robots:=1", "duration:=2.0", "mode:=realtime",
                                   "rate_factor:=2.0", "payload_shape:=square", "placement:=ring")
    assert sim.returncode == 0, sim.stdout + sim.stderr
    x = dict(kv.split("=") for kv in state.split()[1:] if kv.startswith(("x0", "first_x0")))
    assert abs(float(x["x0"]) - float(x["first_x0"])) > 0.01, state      # 0.05 m/s for about 2 s of sim time


def test_external_names_a_robot_of_the_run():
    sim = subprocess.run([sys.executable, "-m", "swarm_sim.node", "--ros-args", "-p", "num_robots:=2",
                          "-p", "external:=[fb7]"], env=env_for(fresh_domain()), capture_output=True, text=True,
                         timeout=60)
    assert sim.returncode == 2 and "parameter 'external': no robot fb7 in this run (fb0, fb1)" in sim.stderr, \
        sim.stderr


def test_agent_that_never_appears_is_failed_and_the_run_goes_on():
    domain = fresh_domain()
    agent = subprocess.Popen([sys.executable, FAKE, "fb0"], env=env_for(domain), stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True)
    try:
        sim = subprocess.run(
            [sys.executable, "-m", "swarm_sim.node", "--ros-args", "-p", "robot_names:=[fb0, ghost]", "-p", "duration:=1.0",
             "-p", "startup_timeout:=6.0"],
            env=env_for(domain), capture_output=True, text=True, timeout=120)
    finally:
        stop(agent)
    log = sim.stdout + sim.stderr
    assert sim.returncode == 0, log
    assert "robot ghost failed: not ready within the 6 s start-up timeout (no agent appeared)" in log


@pytest.mark.parametrize("param, reason", [
    ("payload_shape:=hexagon", "unknown payload preset 'hexagon'"),
    ("payload_file:=/nonexistent.yaml", "cannot read payload file"),
    ("placement:=spiral", "unknown placement"),
    ("mode:=turbo", "mode must be lockstep or realtime"),
    ("executor:=fast", "executor must be events or single"),
    ("duration:=soon", "must be a number"),
])
def test_bad_parameters_are_clear_errors(param, reason):
    out = subprocess.run([sys.executable, "-m", "swarm_sim.node", "--ros-args", "-p", param],
                         env=env_for(fresh_domain()), capture_output=True, text=True, timeout=60)
    assert out.returncode == 2
    assert reason in out.stderr and "Traceback" not in out.stderr


def test_realtime_mode_paces_on_the_wall_clock(tmp_path):
    """realtime: ticks follow the wall clock at rate_factor, using the latest command (no barrier)."""
    domain = fresh_domain()
    report = tmp_path / "report.json"
    agent = subprocess.Popen([sys.executable, FAKE, "fb0"], env=env_for(domain), stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True)
    try:
        sim = subprocess.run(
            [sys.executable, "-m", "swarm_sim.node", "--ros-args", "-p", "num_robots:=1", "-p", "mode:=realtime",
             "-p", "rate_factor:=2.0", "-p", "duration:=3.0", "-p", f"report_file:={report}"],
            env=env_for(domain), capture_output=True, text=True, timeout=120)
    finally:
        stop(agent)
    assert sim.returncode == 0, sim.stdout + sim.stderr
    import json
    r = json.loads(report.read_text())
    assert r["ticks"] == 30
    # 3 simulated seconds at 2x take at least 1.5 s of wall time (a lower bound: a busy machine only adds to it)
    assert r["wall_time_s"] >= 1.5 * 0.95
