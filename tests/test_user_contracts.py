"""What a user brings, over DDS (issue #24): their own controller (examples/scan_follower.py, standard messages
only, started by hand before or after the launcher), a run-wide tick rate, and a simulator killed mid-run."""
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from helpers import env_for, fresh_domain, wait_until

pytestmark = pytest.mark.slow
ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "scan_follower.py"


def launch(domain, *args):
    return subprocess.Popen([sys.executable, "-m", "swarm_bringup.launch", "--domain-id", domain, "--quiet", *args],
                            env=env_for(domain), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def controller(domain, robot):
    return subprocess.Popen([sys.executable, str(EXAMPLE), "--ros-args", "-r", f"__ns:=/{robot}"],
                            env=env_for(domain), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def publishers_appear(domain, topic, timeout):
    """Wait until ``topic`` has a publisher on the domain (the simulator is up)."""
    import rclpy
    ctx = rclpy.Context()
    ctx.init(domain_id=int(domain))
    node = rclpy.create_node("test_probe", context=ctx)
    try:
        return wait_until(lambda: node.count_publishers(topic) > 0, timeout, step=0.2)
    finally:
        node.destroy_node()
        ctx.try_shutdown()


def _states(bag):
    from swarm_bags.bag import load_run
    return load_run(bag, keep_states=True).states


@pytest.mark.parametrize("order", ["controller first", "launcher first"])
def test_a_users_own_controller_drives_its_robot_in_lockstep(tmp_path, order):
    """A plain rclpy node that reads only its robot's scan and answers each with a TwistStamped on cmd_vel: the run
    waits for it, nothing is failed, every tick is answered, and the robot moves."""
    domain, bag = fresh_domain(), tmp_path / "run.mcap"
    ctl = controller(domain, "fb1") if order == "controller first" else None
    proc = launch(domain, "--shape", "circle", "-n", "3", "--external", "fb1", "--duration", "4", "--record", str(bag))
    try:
        if ctl is None:
            assert publishers_appear(domain, "/fb1/proximity", 90), "the simulator did not come up"
            ctl = controller(domain, "fb1")
        out, _ = proc.communicate(timeout=240)
    finally:
        if proc.poll() is None:
            proc.kill()
        ctl.send_signal(signal.SIGINT)
        ctl.communicate(timeout=20)
    assert proc.returncode in (0, 1), out
    summary = json.loads(bag.with_name("run.summary.json").read_text())
    assert summary["failed_robots"] == [] and summary["ticks"] == 40 and summary["complete"], out
    states = _states(bag)
    first, last = states[0].poses[1], states[-1].poses[1]
    assert abs(last.x - first.x) + abs(last.y - first.y) + abs(last.theta - first.theta) > 0.05   # it drove


def test_a_run_at_20_hz_works_end_to_end(tmp_path):
    """--tick-rate sets the simulator's and the agents' tick_rate: twice the ticks, none failed."""
    domain, bag = fresh_domain(), tmp_path / "run.mcap"
    proc = launch(domain, "--shape", "square", "-n", "3", "--tick-rate", "20", "--duration", "5", "--record", str(bag))
    out, _ = proc.communicate(timeout=240)
    assert proc.returncode in (0, 1), out
    summary = json.loads(bag.with_name("run.summary.json").read_text())
    assert summary["ticks"] == 100 and summary["failed_robots"] == [] and summary["complete"], out
    from swarm_bags.bag import metadata
    recorded = json.loads(metadata(bag)["swarm_run"]["parameters"])
    rates = {node: p["tick_rate"] for node, p in recorded.items() if "tick_rate" in p}
    assert set(rates.values()) == {20.0} and len(rates) == 4, rates      # the simulator and every agent


def _processes(domain, module):
    """Pids of processes running ``module`` on this ROS_DOMAIN_ID."""
    out = []
    for p in Path("/proc").iterdir():
        try:
            if p.name.isdigit() and module.encode() in (p / "cmdline").read_bytes() and \
                    f"ROS_DOMAIN_ID={domain}".encode() in (p / "environ").read_bytes().split(b"\0"):
                out.append(int(p.name))
        except OSError:
            continue
    return out


def test_a_killed_simulator_ends_the_run_promptly_with_a_readable_bag(tmp_path):
    """kill -9 of the simulator mid-run: the launcher is back within 10 s with exit 3 and a line naming it, and
    the bag is finalized (an independent reader reads it to the last tick recorded)."""
    domain, bag = fresh_domain(), tmp_path / "run.mcap"
    proc = launch(domain, "--shape", "square", "-n", "3", "--duration", "900", "--record", str(bag))
    try:
        assert publishers_appear(domain, "/swarm/state", 90), "the simulator did not come up"
        assert wait_until(lambda: bag.exists() and bag.stat().st_size > 100_000, 120, step=0.2), "the run did not go"
        pids = _processes(domain, "swarm_sim.node")
        assert pids, "no simulator process found"
        killed = time.monotonic()
        for pid in pids:
            subprocess.run(["kill", "-9", str(pid)], check=False)
        out, _ = proc.communicate(timeout=120)
        took = time.monotonic() - killed
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 3 and "the simulator exited with -9" in out, out
    assert took <= 10.0, f"the launcher took {took:.1f} s after the simulator was killed:\n{out}"
    from rosbags.highlevel import AnyReader
    with AnyReader([bag]) as reader:                     # finalized: an independent reader reads it whole
        conns = [c for c in reader.connections if c.topic == "/swarm/state"]
        ticks = [reader.deserialize(raw, c.msgtype).tick for c, _, raw in reader.messages(connections=conns)]
    assert ticks[0] == 0 and len(ticks) > 20 and ticks == sorted(ticks)
