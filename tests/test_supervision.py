"""A run you can trust: supervision (kill -9 of the launcher), isolation (domain check, a recorder records only its
run), limits, parameter checks, provenance and clean errors on every entry point."""
import json
import os
import signal
import subprocess
import sys
import time

import pytest
import yaml

from helpers import env_for, fresh_domain, wait_until
from test_launch import leftovers, start_run

LAUNCH = [sys.executable, "-m", "swarm_bringup.launch"]


@pytest.mark.slow
def test_kill_9_of_the_launcher_leaves_no_process_and_a_finalized_bag(tmp_path):
    from swarm_bags.bag import summary
    domain = fresh_domain()
    bag = tmp_path / "killed.mcap"
    proc = start_run(domain, "--shape", "circle", "-n", "4", "--duration", "600", "--record", str(bag), "--quiet")
    os.kill(proc.pid, signal.SIGKILL)
    proc.communicate(timeout=30)
    assert wait_until(lambda: leftovers(domain) == [], timeout=5.0), leftovers(domain)
    s = summary(bag)                               # the recorder finished the file on its way out
    assert not s["complete"] and "before the end of the run was announced" in s["end_reason"]
    assert s["tick_gaps"] == 0 and s["tick_repeats"] == 0
    # each child ended on its SIGTERM cleanly: a node shut down mid-tick does not die with a traceback
    crashed = [f.name for f in (tmp_path / "killed.logs").glob("*.log") if "Traceback" in f.read_text(errors="replace")]
    assert crashed == [], crashed


@pytest.mark.slow
def test_a_second_run_on_the_same_domain_is_refused():
    domain = fresh_domain()
    first = start_run(domain, "--shape", "circle", "-n", "3", "--duration", "600", "--no-record", "--quiet", tick=10)
    second = subprocess.run([*LAUNCH, "--domain-id", domain, "-n", "3", "--no-record"], env=env_for(domain),
                            capture_output=True, text=True, timeout=60)
    first.send_signal(signal.SIGINT)
    first.communicate(timeout=60)
    assert second.returncode == 2, second.stdout + second.stderr
    assert "another run" in second.stderr and "Traceback" not in second.stderr
    assert first.returncode == 130
    assert wait_until(lambda: leftovers(domain) == [], timeout=5.0)


@pytest.mark.slow
def test_the_recorder_records_only_its_own_run(tmp_path, ros_context):
    """A second tick 0 (another run on the domain) ends the recording: the bag keeps only the first run."""
    import rclpy
    from rclpy.duration import Duration
    from swarm_msgs.msg import SwarmState

    from swarm_bags.bag import summary
    from swarm_ros_util import RELIABLE
    domain = fresh_domain()
    bag = tmp_path / "only-mine.mcap"
    rec = subprocess.Popen([sys.executable, "-m", "swarm_bags.recorder", str(bag)], env=env_for(domain),
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    ctx = rclpy.Context()
    ctx.init(domain_id=int(domain))
    node = rclpy.create_node("swarm_sim", context=ctx)     # plays the simulator of two runs in a row
    pub = node.create_publisher(SwarmState, "/swarm/state", RELIABLE)
    try:
        assert wait_until(lambda: pub.get_subscription_count() > 0, timeout=30), "the recorder never subscribed"
        for tick in [0, 1, 2, 3, 4, 0, 1, 2]:
            m = SwarmState(tick=tick, robots=["fb0"], contact=[True], failed=[False], load_shares=[1.0])
            m.header.stamp.sec, m.header.stamp.nanosec = divmod(tick * 100_000_000, 1_000_000_000)
            pub.publish(m)
            # one tick at a time, as a simulator sends them: the recorder has this one before the next goes
            assert pub.wait_for_all_acked(Duration(seconds=10)), f"tick {tick} was not acknowledged"
        out, _ = rec.communicate(timeout=30)              # it stops by itself
    finally:
        node.destroy_node()
        ctx.try_shutdown()
        if rec.poll() is None:
            rec.kill()
    assert rec.returncode == 0, out
    s = summary(bag)
    assert s["ticks"] == 4 and s["message_counts"]["/swarm/state"] == 5 and s["tick_repeats"] == 0
    assert "second tick 0" in s["end_reason"]


@pytest.mark.slow
def test_a_node_configuration_error_fails_the_run_at_once(tmp_path):
    params = tmp_path / "bad.yaml"
    params.write_text('/**:\n  ros__parameters:\n    disperse_time: "ten"\n')
    domain = fresh_domain()
    out = subprocess.run([*LAUNCH, "--domain-id", domain, "-n", "3", "--duration", "600", "--no-record",
                          "--params", str(params)], env=env_for(domain), capture_output=True, text=True, timeout=120)
    assert out.returncode == 2, out.stdout + out.stderr
    assert "parameter 'disperse_time' must be a number, got 'ten'" in out.stderr and "Traceback" not in out.stderr
    assert wait_until(lambda: leftovers(domain) == [], timeout=5.0)


@pytest.mark.parametrize("content, reason", [
    ("/**:\n  ros__parameters:\n    bogus_param: 3\n", "unknown parameter 'bogus_param'"),
    ("swarm_sim:\n  ros__parameters:\n    rab_range_nosie: 0.1\n", "did you mean 'rab_range_noise'"),
    ("/**/agent:\n  ros__parameters:\n    disperse_tim: 5.0\n", "did you mean 'disperse_time'"),
    ("swarm_sim: [\n", "not valid YAML"),
    ("swarm_sim:\n  rab_range: 2\n", "has no 'ros__parameters'"),
])
def test_bad_parameter_files_are_refused_before_anything_starts(tmp_path, content, reason):
    params = tmp_path / "p.yaml"
    params.write_text(content)
    out = subprocess.run([*LAUNCH, "-n", "3", "--params", str(params)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and reason in out.stderr and "Traceback" not in out.stderr, out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


@pytest.mark.ros
def test_a_node_started_alone_rejects_an_unknown_parameter():
    out = subprocess.run([sys.executable, "-m", "swarm_sim.node", "--ros-args", "-p", "rab_rnage:=2.0"],
                         env=env_for(fresh_domain()), capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and "did you mean 'rab_range'" in out.stderr and "Traceback" not in out.stderr


@pytest.mark.parametrize("args, reason", [
    (["-n", "501"], "at most 500 robots"),
    (["-n", "250", "--method", "oddrugs"], "the planner takes at most 200 robots"),
    (["-n", "10", "--payload", "SMALL", "--scale", "1"], "only 7 foot-bots fit"),
    (["-n", "30", "--scale", "1"], "foot-bots fit round the payload 'cross'"),
    (["-n", "30", "--scale", "big"], "--scale must be a positive number or auto, got big"),
    (["-n", "3", "--record", "/proc/x.mcap"], "cannot write there"),
    (["-n", "3", "--agents-per-process", "0"], "--agents-per-process must be a positive integer"),
    (["-n", "3", "--startup-timeout", "0"], "--startup-timeout must be positive"),
    (["-n", "3", "--params", "noisey"], "no such file"),
])
def test_bad_launcher_arguments_are_one_line_and_quick(tmp_path, args, reason):
    from oddrugs_planner.grasp import fit_count
    from swarm_core.payload import preset
    if "fit round the payload 'cross'" in reason:
        reason = f"only {fit_count(preset('cross').vertices)} {reason}"   # the planner's own count
    small = tmp_path / "small.yaml"
    small.write_text("vertices: [[0, 0], [0.2, 0], [0.2, 0.2], [0, 0.2]]\n")
    args = [str(small) if a == "SMALL" else a for a in args]
    t0 = time.monotonic()
    out = subprocess.run([*LAUNCH, *args], capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and reason in out.stderr and "Traceback" not in out.stderr, out.stderr
    assert time.monotonic() - t0 < 10.0          # the bound: a refusal, not a run


@pytest.mark.parametrize("module, prog", [
    ("swarm_bringup.launch", "swarm-launch"), ("swarm_bringup.demo", "swarm-demo"), ("swarm_sim.node", "swarm-sim"),
    ("swarm_agent.node", "swarm-agent"), ("oddrugs_planner.node", "swarm-planner"), ("oddrugs_planner.cli", "swarm-plan"),
    ("swarm_bags.recorder", "swarm-record"), ("swarm_view.replay", "swarm-replay"),
    ("swarm_studies.experiments", "swarm-experiments"), ("swarm_studies.equilibria", "swarm-equilibria"),
])
def test_every_entry_point_has_help_without_starting_anything(module, prog):
    out = subprocess.run([sys.executable, "-m", module, "--help"], env=env_for(fresh_domain()), capture_output=True,
                         text=True, timeout=30)
    assert out.returncode == 0 and out.stdout.startswith(f"usage: {prog}"), out.stdout[:200] + out.stderr


def test_launcher_help_gives_each_option_help_and_one_default():
    out = subprocess.run([*LAUNCH, "--help"], capture_output=True, text=True, timeout=30).stdout
    out = out.split("options:", 1)[1]
    assert "(default: (default" not in out and out.count("(default:") >= 10
    for option in ("--robots", "--method", "--placement", "--seed", "--mode"):
        block = out.split(option, 1)[1].split("\n  -", 1)[0]
        assert "(default:" in block, option


@pytest.mark.parametrize("args, reason", [
    (["--json"], "--json goes with --summary"),
    (["--plot", "/proc/nope/x.png"], "cannot write there"),
    (["--animate", "x.mp4"], "ffmpeg"),
    (["--animate", "x.avi"], ".gif or .mp4"),
])
def test_replay_bad_arguments_are_one_line(tmp_path, args, reason):
    from test_bag import write_bag
    bag = tmp_path / "b.mcap"
    write_bag(bag, 20)
    from matplotlib import animation
    if "ffmpeg" in reason and animation.writers.is_available("ffmpeg"):
        pytest.skip("ffmpeg is installed here: .mp4 works")
    out = subprocess.run([sys.executable, "-m", "swarm_view.replay", str(bag), *args], capture_output=True,
                         text=True, timeout=60, cwd=tmp_path)
    assert out.returncode == 2 and reason in out.stderr and "Traceback" not in out.stderr, out.stderr


def test_every_parameter_a_method_sets_is_left_to_the_launcher_in_the_installed_files():
    """`--params agent` (the installed file, edited) must not undo a method's own settings: every parameter that a
    method or a dispersion changes is commented out there."""
    from swarm_agent import methods
    from swarm_agent.controller import DISPERSIONS
    from swarm_bringup.parameters import LAUNCHER_SETS
    changed = set().union(*(m.params for m in methods.METHODS.values()), *(d.params for d in DISPERSIONS.values()))
    assert changed <= LAUNCHER_SETS["agent"], changed - LAUNCHER_SETS["agent"]


def test_installed_config_files_list_every_parameter_with_its_default():
    import math
    import re

    from swarm_bringup.config import installed
    from swarm_bringup.parameters import CONFIG_HEADERS, LAUNCHER_SETS, installed_texts, tables
    t = tables()
    for fname, text in installed_texts().items():         # as 'make config' writes them
        assert installed()[fname.removesuffix(".yaml")].read_text() == text, f"{fname}: run 'make config'"
    for key, (fname, section, _) in CONFIG_HEADERS.items():
        text = installed()[fname.removesuffix(".yaml")].read_text()
        active = yaml.safe_load(text)[section]["ros__parameters"]
        commented = set(re.findall(r"^    # (\w+): ", text, re.M))
        assert set(active) | commented == set(t[key]), set(t[key]) ^ (set(active) | commented)
        assert commented == LAUNCHER_SETS[key] & set(t[key])
        for name, value in active.items():
            default = t[key][name][0]
            same = value == default or (isinstance(default, float) and math.isnan(default) and math.isnan(value))
            if isinstance(default, list):
                same = len(value) == len(default) and all(
                    a == b or (isinstance(b, float) and math.isnan(b) and math.isnan(a)) for a, b in zip(value, default))
            assert same, (fname, name, value, default)


def test_summary_reports_gaps_repeats_and_provenance_as_flat_keys(tmp_path):
    from mcap.writer import Writer
    from rclpy.serialization import serialize_message
    from swarm_msgs.msg import SwarmState

    from swarm_bags.bag import summary
    from swarm_core.msgdefs import message_definition
    bag = tmp_path / "gappy.mcap"
    with open(bag, "wb") as f:
        w = Writer(f)
        w.start(profile="ros2")
        sid = w.register_schema("swarm_msgs/msg/SwarmState", "ros2msg",
                                message_definition("swarm_msgs/msg/SwarmState").encode())
        cid = w.register_channel("/swarm/state", "cdr", sid, {"offered_qos_profiles": ""})
        for i, k in enumerate([0, 1, 2, 5, 6, 6, 7]):
            m = SwarmState(tick=k, robots=["fb0"], contact=[True], failed=[False], load_shares=[1.0])
            m.header.stamp.sec, m.header.stamp.nanosec = divmod(k * 100_000_000, 1_000_000_000)
            w.add_message(cid, log_time=i * 100_000_000, data=serialize_message(m), publish_time=i)
        w.add_metadata("swarm_run", {"end_reason": "completed", "parameters": "{}",
                                     "run": json.dumps({"method": "potential", "seed": 4, "domain_id": 45})})
        w.finish()
    s = summary(bag)
    assert (s["tick_gaps"], s["tick_repeats"], s["complete"]) == (2, 1, False)
    assert (s["method"], s["seed"], s["domain_id"]) == ("potential", 4, 45)
    assert not any(isinstance(v, str) and v.startswith("{") for v in s.values())    # no JSON inside the JSON
