"""End to end through the launcher: a real graph, a bag read back by rosbags, replay, summary, SIGINT."""
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from helpers import Listener, env_for, fresh_domain, wait_until

pytestmark = pytest.mark.slow


def leftovers(domain: str) -> list:
    """Processes (other than this one) started with this ROS_DOMAIN_ID."""
    return [cmd for _, cmd in processes(domain)]


def processes(domain: str) -> list:
    """(pid, command line) of the project's processes (other than this one) started with this ROS_DOMAIN_ID."""
    out = []
    for p in Path("/proc").iterdir():
        if not p.name.isdigit() or int(p.name) == os.getpid():
            continue
        try:
            env = (p / "environ").read_bytes().split(b"\0")
            cmd = (p / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if f"ROS_DOMAIN_ID={domain}".encode() in env and "swarm" in cmd:
            out.append((int(p.name), cmd))
    return out


class StateListener(Listener):
    """Collects /swarm/state in this process (its own context on the run's domain)."""

    def __init__(self, domain):
        from swarm_msgs.msg import SwarmState

        from swarm_ros_util import RELIABLE
        super().__init__(domain, SwarmState, "/swarm/state", RELIABLE)

    def explain(self, proc) -> str:
        """Why a run did not get going: what the launcher printed (it is stopped first)."""
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
        try:
            out, _ = proc.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, _ = proc.communicate()
        return f"{len(self.msgs)} states heard; the launcher (exit {proc.returncode}) said:\n{out}"


def launch(domain, *args, **kw):
    return subprocess.Popen([sys.executable, "-m", "swarm_bringup.launch", "--domain-id", domain, *args],
                            env=env_for(domain), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)


def start_run(domain, *args, tick=20):
    """A launcher started with ``args``, returned once its run is under way (``tick`` seen on /swarm/state)."""
    listener = StateListener(domain)
    try:
        proc = launch(domain, *args)
        assert listener.wait_for(lambda ms: ms and ms[-1].tick >= tick, timeout=120), listener.explain(proc)
    finally:
        listener.close()
    return proc


@pytest.fixture(scope="module")
def recorded(tmp_path_factory, ros_context):
    domain = fresh_domain()
    bag = tmp_path_factory.mktemp("run") / "run.mcap"
    listener = StateListener(domain)
    try:
        proc = launch(domain, "--shape", "circle", "-n", "3", "--duration", "25", "--record", str(bag), "--plot",
                      "--wait-subscribers", "1")
        out, _ = proc.communicate(timeout=240)
        listener.wait_for(lambda ms: ms and ms[-1].tick == 250, timeout=10)   # the last tick may still be in flight
    finally:
        listener.close()
    return dict(domain=domain, bag=bag, code=proc.returncode, out=out, live=listener.msgs)


def test_launch_exits_cleanly_and_leaves_nothing(recorded):
    assert recorded["code"] == 0, recorded["out"]
    assert leftovers(recorded["domain"]) == []
    assert "summary (from the bag)" in recorded["out"]
    assert recorded["bag"].with_suffix(".png").stat().st_size > 20_000


def test_bag_opens_in_rosbags_with_expected_topics_and_counts(recorded):
    from rosbags.highlevel import AnyReader
    with AnyReader([recorded["bag"]]) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        types = {c.topic: c.msgtype for c in reader.connections}
        last = None
        for conn, _, raw in reader.messages([c for c in reader.connections if c.topic == "/swarm/state"]):
            last = reader.deserialize(raw, conn.msgtype)
    ticks = 251                                                   # 25 s at 10 Hz, ticks 0..250
    for t in ["/clock", "/swarm/state"] + [f"/fb{i}/{s}" for i in range(3) for s in ("proximity", "rab")]:
        assert counts[t] == ticks, (t, counts[t])
    for i in range(3):                                            # the answer to the last tick is not awaited
        assert counts[f"/fb{i}/actuation"] in (ticks - 1, ticks)
        assert f"/fb{i}/cmd_vel" not in counts and f"/fb{i}/rab_data" not in counts   # one answer per tick
    assert counts["/payload/polygon"] == 1 and counts["/payload/com"] == 1
    assert counts["/swarm/status"] >= 3 * 25
    assert types["/fb0/proximity"] == "sensor_msgs/msg/LaserScan"
    assert types["/fb0/actuation"] == "swarm_msgs/msg/Actuation"
    assert types["/swarm/state"] == "swarm_msgs/msg/SwarmState"
    assert last.tick == 250 and len(last.robots) == 3


def test_bag_opens_with_mcap_ros2_and_has_rosbag2_metadata(recorded):
    from mcap.reader import make_reader
    with open(recorded["bag"], "rb") as f:
        reader = make_reader(f)
        header = reader.get_header()
        summ = reader.get_summary()
    assert header.profile == "ros2"
    assert summ.statistics.message_count == sum(summ.statistics.channel_message_counts.values()) > 0
    chans = {c.topic: c for c in summ.channels.values()}
    assert chans["/swarm/state"].message_encoding == "cdr"
    assert "transient_local" in chans["/payload/polygon"].metadata["offered_qos_profiles"]
    assert chans["/swarm/state"].metadata["topic_type_hash"].startswith("RIHS01_")
    assert summ.schemas[chans["/swarm/state"].schema_id].encoding == "ros2msg"
    assert summ.chunk_indexes, "the bag is not chunked"


def test_bag_has_what_a_viewer_needs(recorded):
    """Read with the mcap library only: /tf has every robot at every tick, /tf_static is there, /swarm/markers draws
    every robot and the payload in world, and every scan's frame is reachable from world through /tf."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    tf_ticks, static, scan_frames, scene = [], [], set(), None
    with open(recorded["bag"], "rb") as f:
        for _, ch, _, m in make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages(
                topics=["/tf", "/tf_static", "/swarm/markers", "/fb0/proximity", "/fb1/proximity", "/fb2/proximity"]):
            if ch.topic == "/tf":
                tf_ticks.append({(t.header.frame_id, t.child_frame_id) for t in m.transforms})
            elif ch.topic == "/tf_static":
                static.append({(t.header.frame_id, t.child_frame_id) for t in m.transforms})
            elif ch.topic == "/swarm/markers":
                scene = m
            else:
                scan_frames.add(m.header.frame_id)
    robots = {("world", f"fb{i}/base_link") for i in range(3)}
    assert len(tf_ticks) == 251 and all(t == robots | {("world", "payload")} for t in tf_ticks)
    assert static == [{("payload", "payload/com")}]
    assert scan_frames == {child for _, child in robots}            # each scan's frame is a child of world in /tf
    drawn = [mk for mk in scene.markers if mk.action == 0]          # ADD (the first marker clears the last scene)
    assert {mk.header.frame_id for mk in drawn} == {"world"}
    assert sorted(mk.text for mk in drawn if mk.ns == "names") == ["fb0", "fb1", "fb2"]
    assert sum(mk.ns == "robots" for mk in drawn) == 3
    (outline,) = [mk for mk in drawn if mk.ns == "payload"]
    assert len(outline.points) >= 4 and (outline.points[0].x, outline.points[0].y) == \
        (outline.points[-1].x, outline.points[-1].y)


def test_bag_says_how_it_was_made_and_that_it_is_whole(recorded):
    from swarm_bags.bag import metadata, summary
    meta = metadata(recorded["bag"])["swarm_run"]
    run = json.loads(meta["run"])
    assert run["robots"] == 3 and run["seed"] == 0 and run["domain_id"] == int(recorded["domain"])
    assert run["command"].startswith("swarm_bringup") or "launch" in run["command"]
    assert run["version"] and run["version"] != "unknown"
    params = json.loads(meta["parameters"])
    assert {"/swarm_sim", "/fb0/agent", "/fb1/agent", "/fb2/agent", "/recorder", "/oddrugs_planner"} <= set(params)
    assert params["/swarm_sim"]["duration"] == 25.0 and params["/fb0/agent"]["num_robots"] == 3
    s = summary(recorded["bag"])
    assert s["end_reason"] == "completed" and s["complete"] and s["domain_id"] == int(recorded["domain"])


def test_summary_matches_what_the_simulator_published(recorded):
    live = recorded["live"]
    assert live and live[0].tick == 0, "the listener missed the start of the run"
    out = subprocess.run([sys.executable, "-m", "swarm_view.replay", str(recorded["bag"]), "--summary", "--json"],
                         capture_output=True, text=True, timeout=60)
    s = json.loads(out.stdout)
    final = live[-1]
    assert final.tick == s["ticks"] == 250
    assert s["final_com_error_m"] == pytest.approx(final.com_error, abs=1e-12)
    assert s["final_viable"] == final.viable
    first_viable = next(m for m in live if m.viable)
    assert s["time_to_viable_s"] == pytest.approx(first_viable.header.stamp.sec + first_viable.header.stamp.nanosec * 1e-9)
    shares = dict(zip(final.robots, final.load_shares))
    for r, v in s["final_load_shares"].items():
        assert v == pytest.approx(shares[r])
    # the paper's claim on the circle with 3 robots: viable, a few centimetres or less
    assert s["final_viable"] and s["final_com_error_m"] < 0.03


def test_replay_republishes_in_order_with_scaled_timing(recorded, ros_context):
    domain = fresh_domain()
    listener = StateListener(domain)
    try:
        rate = 4.0
        out = subprocess.run([sys.executable, "-m", "swarm_view.replay", str(recorded["bag"]), "--rate", str(rate),
                              "--topics", "/swarm/state", "/clock", "--delay", "4"],
                             env=env_for(domain), capture_output=True, text=True, timeout=120)
        listener.wait_for(lambda ms: ms and ms[-1].tick == 250, timeout=10)
    finally:
        listener.close()
    assert out.returncode == 0, out.stdout + out.stderr
    ticks = [m.tick for m in listener.msgs]
    assert len(ticks) >= 240, f"received {len(ticks)} of 251"
    assert ticks == sorted(ticks) and len(set(ticks)) == len(ticks)
    sim_span = (listener.msgs[-1].header.stamp.sec + listener.msgs[-1].header.stamp.nanosec * 1e-9) - \
               (listener.msgs[0].header.stamp.sec + listener.msgs[0].header.stamp.nanosec * 1e-9)
    wall_span = listener.wall[-1] - listener.wall[0]
    assert wall_span >= 0.9 * sim_span / rate          # paced at the rate (a busy machine can only slow it)


def test_sigint_mid_run_leaves_a_finalized_bag(tmp_path):
    from rosbags.highlevel import AnyReader
    domain = fresh_domain()
    bag = tmp_path / "interrupted.mcap"
    # once the run is under way (5 simulated seconds), Ctrl-C
    proc = start_run(domain, "--shape", "square", "-n", "3", "--duration", "600", "--record", str(bag), tick=50)
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 130, out
    assert "SIGINT" in out
    with AnyReader([bag]) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert counts["/swarm/state"] > 10
    from swarm_bags.bag import summary
    s = summary(bag)
    assert s["end_reason"] == "interrupted (SIGINT)" and not s["complete"]
    from mcap.reader import make_reader
    with open(bag, "rb") as f:
        assert make_reader(f).get_summary() is not None        # finished: summary and statistics written
    assert leftovers(domain) == []


def test_a_recorder_that_falls_behind_loses_nothing(tmp_path):
    """A recorder stopped mid-run (SIGSTOP: a loaded machine; CI once got a bag without the last 82 of 201 ticks)
    loses nothing: the simulator holds within recorder_window (100) ticks of what the recorder has written, says so
    in its log, and goes on when the recorder does. Without the hold it ran on past the writers' 200 ticks of history
    and the bag began at 9.5 s."""
    domain = fresh_domain()
    bag = tmp_path / "paused.mcap"
    log = Path(str(bag.with_suffix("")) + ".logs") / "sim.log"
    listener = StateListener(domain)
    try:
        proc = launch(domain, "--shape", "square", "-n", "3", "--duration", "50", "--record", str(bag), "--quiet")
        assert listener.wait_for(lambda ms: ms and ms[-1].tick >= 20, timeout=120), listener.explain(proc)
        (rec,) = [pid for pid, cmd in processes(domain) if "swarm_bags.recorder" in cmd]
        os.kill(rec, signal.SIGSTOP)
        try:
            paused = listener.msgs[-1].tick
            held = wait_until(lambda: "for the recorder" in log.read_text() or listener.msgs[-1].tick > paused + 250,
                              timeout=120)
            ahead = listener.msgs[-1].tick - paused
        finally:
            os.kill(rec, signal.SIGCONT)
        out, _ = proc.communicate(timeout=240)
    finally:
        listener.close()
    assert held and ahead <= 100 + 12, (ahead, out)     # (+ the ticks the recorder wrote since its last report)
    from swarm_bags.bag import load_run, summary
    assert load_run(bag).ticks == list(range(501)), out
    assert summary(bag)["complete"] and proc.returncode in (0, 1), out


def test_bad_arguments_are_clear_errors(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"vertices": [[0, 0], [1, 0]]}')
    for args, reason in ([["--robots", "0"], "--robots must be at least 1"],
                         [["--payload", str(bad)], "at least 3 vertices"],
                         [["--params", "/nonexistent.yaml"], "no such file"]):
        out = subprocess.run([sys.executable, "-m", "swarm_bringup.launch", *args], capture_output=True, text=True,
                             timeout=60)
        assert out.returncode == 2 and reason in out.stderr and "Traceback" not in out.stderr


def test_several_agents_in_one_process_with_a_params_file(tmp_path):
    """The way past ~50 robots: agent nodes sharing a process; parameters for all nodes from one YAML file."""
    params = tmp_path / "p.yaml"
    params.write_text("swarm_sim:\n  ros__parameters:\n    rab_range: 2.5\n"
                      "/**:\n  ros__parameters:\n    disperse_max_speed: 0.08\n")
    domain = fresh_domain()
    bag = tmp_path / "shared.mcap"
    proc = launch(domain, "--shape", "square", "-n", "4", "--duration", "20", "--agents-per-process", "4",
                  "--params", str(params), "--record", str(bag), "--quiet")
    out, _ = proc.communicate(timeout=240)
    s = json.loads((tmp_path / "shared.summary.json").read_text())
    assert proc.returncode == (0 if s["final_viable"] else 1), out      # the exit status says what the bag says
    logs = sorted(p.name for p in Path(str(bag.with_suffix("")) + ".logs").glob("agent*.log"))
    assert logs == ["agent-fb0..fb3.log"]                     # one process ran all four
    assert s["robots"] == 4 and not s["failed_robots"]
    assert s["message_counts"]["/fb3/actuation"] >= 200          # every agent answered every tick
    assert leftovers(domain) == []


def test_a_crashed_agent_does_not_stop_the_run(tmp_path):
    domain = fresh_domain()
    bag = tmp_path / "crash.mcap"
    proc = start_run(domain, "--shape", "circle", "-n", "3", "--duration", "120", "--record", str(bag), "--quiet",
                     "--agents-per-process", "1")
    victim = None
    for p in Path("/proc").iterdir():
        try:
            cmd = (p / "cmdline").read_bytes().replace(b"\0", b" ").decode()
            env = (p / "environ").read_bytes()
        except OSError:
            continue
        if "swarm_agent.node" in cmd and "__ns:=/fb1" in cmd and f"ROS_DOMAIN_ID={domain}".encode() in env:
            victim = int(p.name)
    assert victim, "agent fb1 not found"
    os.kill(victim, signal.SIGKILL)
    out, _ = proc.communicate(timeout=300)
    s = json.loads((tmp_path / "crash.summary.json").read_text())
    assert proc.returncode == (0 if s["final_viable"] else 1), out
    assert "agent-fb1 died" in out
    assert s["failed_robots"] == ["fb1"]
    assert s["duration_s"] == pytest.approx(120.0)               # the run went on to its end
    assert leftovers(domain) == []


def test_a_fault_is_in_the_bag_and_a_bad_one_is_refused(tmp_path):
    """--fault fb1:stop@2: the event on /swarm/events, fb1 failed in /swarm/state from then on and no carrier;
    a bad specification is one line, exit 2, before anything starts."""
    from swarm_msgs.msg import SwarmState

    from swarm_bags.bag import iter_messages
    domain = fresh_domain()
    bad = subprocess.run([sys.executable, "-m", "swarm_bringup.launch", "--domain-id", domain, "-n", "3",
                          "--fault", "fb7:stop@2"], env=env_for(domain), capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "no robot 'fb7' in this run" in bad.stderr and "Traceback" not in bad.stderr
    bag = tmp_path / "run.mcap"
    proc = launch(domain, "--shape", "square", "-n", "3", "--duration", "5", "--record", str(bag), "--quiet",
                  "--fault", "fb1:stop@2")
    out, _ = proc.communicate(timeout=240)
    assert proc.returncode in (0, 1), out
    events, states = [], []
    for topic, _, _, _, m in iter_messages(bag, topics=["/swarm/events", "/swarm/state"]):
        (events if topic == "/swarm/events" else states).append(m)
    assert [(e.robot, e.kind, e.tick) for e in events] == [("fb1", "stop", 20)]
    for m in states:
        failed = m.tick >= 20
        assert (m.status[1] == SwarmState.FAILED) == failed and bool(m.failed[1]) == failed
        assert not (failed and m.contact[1])
    assert "failed robots    fb1" in out


def test_the_survivors_of_a_stopped_robot_rebalance_over_dds(tmp_path):
    """Issue #16's first 'done when', on the real graph: peanut, 10 robots, potential-refine, fb3 stopped at 20 s.
    The nine survivors remember its body (ghosts), do not take it for the payload and end within 5 mm among
    themselves; the bag has the event and fb3 failed."""
    domain = fresh_domain()
    bag = tmp_path / "stop.mcap"
    proc = launch(domain, "--shape", "peanut", "-n", "10", "--method", "potential-refine", "--duration", "60",
                  "--record", str(bag), "--quiet", "--fault", "fb3:stop@20")
    out, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, out
    s = json.loads((tmp_path / "stop.summary.json").read_text())
    assert s["failed_robots"] == ["fb3"] and s["complete"]
    assert [(e["robot"], e["kind"]) for e in s["events"]] == [("fb3", "stop")]
    assert s["final_com_error_m"] <= 0.005


def test_the_planned_survivors_replan_through_the_service(tmp_path):
    """oddrugs on the peanut, fb3 taken off at 20 s: every survivor asks /plan_grasp for the nine it hears and takes
    its slot of the same assignment (no agent failure while the planner works; on time, at 32 s, unless the machine
    is too slow for the planner, which the log says), and the nine end within 1 cm (without re-planning: 6.4 cm)."""
    domain = fresh_domain()
    bag = tmp_path / "replan.mcap"
    proc = launch(domain, "--shape", "peanut", "-n", "10", "--method", "oddrugs", "--duration", "60",
                  "--record", str(bag), "--quiet", "--fault", "fb3:remove@20")
    out, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, out
    s = json.loads((tmp_path / "replan.summary.json").read_text())
    assert [e["kind"] for e in s["events"]] == ["remove"] and s["complete"]
    logs = "".join(p.read_text() for p in (tmp_path / "replan.logs").glob("agent-*.log"))
    assert logs.count("re-planned for 9 robots, from t = ") == 9
    assert s["final_com_error_m"] <= 0.01


def test_a_run_whose_agents_are_slow_to_stop_is_a_complete_bag(tmp_path):
    """Agent processes that take 4 s each to exit once stopped (a loaded machine: stopping 10-50 of them takes
    seconds): the launcher tells the recorder the run has ended once the simulator has exited, before it stops the
    agents, so the bag is whole and says how the run ended. Before: the recorder saw the simulator gone with no word
    from a launcher for 2 s (recorder.SIM_GONE_GRACE), gave up, and the bag was incomplete ("the simulator left the
    graph (no end announced by a launcher)")."""
    domain = fresh_domain()
    bag = tmp_path / "slow.mcap"
    slow = f"{sys.executable} {Path(__file__).with_name('slow_exit.py')} 4"
    proc = launch(domain, "--shape", "square", "-n", "3", "--duration", "5", "--record", str(bag), "--quiet",
                  "--agent-prefix", slow)
    out, _ = proc.communicate(timeout=300)
    assert proc.returncode == 1, out      # a completed run, not viable yet at 5 s
    s = json.loads((tmp_path / "slow.summary.json").read_text())
    assert (s["complete"], s["end_reason"]) == (True, "completed"), out
