"""Collective transport over DDS (issue #28): swarm-launch --goal, as a user runs it: the agents grip and take the
payload to the goal, the bag holds /swarm/forces (read back by rosbags, an independent library) and the agents'
TRANSPORT states, and the bag's transport metrics are the ones the offline loop computes for the same run."""
import json
import subprocess
import sys

import pytest
import yaml

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def transported(tmp_path_factory):
    from helpers import env_for, fresh_domain
    tmp = tmp_path_factory.mktemp("transport")
    params = tmp / "agents.yaml"
    params.write_text(yaml.safe_dump({"/**/agent": {"ros__parameters": {"transport_start": 25.0}}}))
    domain, bag = fresh_domain(), tmp / "run.mcap"
    argv = [sys.executable, "-m", "swarm_bringup.launch", "--domain-id", domain, "--quiet", "--shape", "peanut",
            "-n", "6", "--method", "potential-refine", "--goal", "1.2,0.4", "--duration", "50", "--seed", "2",
            "--params", str(params), "--record", str(bag)]
    proc = subprocess.run(argv, env=env_for(domain), capture_output=True, text=True, timeout=400)
    return dict(proc=proc, bag=bag, params=params)


def test_the_swarm_takes_the_payload_to_the_goal_over_dds(transported):
    proc, bag = transported["proc"], transported["bag"]
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
    s = json.loads(bag.with_name("run.summary.json").read_text())
    assert s["goal_reached"] and s["final_goal_distance_m"] < 0.1 and s["robots_gripping"] == 6, s
    assert s["transport_start_s"] == pytest.approx(25.0, abs=0.15) and not s["payload_moved"]
    assert "transport        from 25.0 s" in proc.stdout and "reached in" in proc.stdout


def test_the_bag_holds_the_forces_and_the_transport_states(transported):
    from rosbags.highlevel import AnyReader
    with AnyReader([transported["bag"]]) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        types = {c.topic: c.msgtype for c in reader.connections}
        forces = [reader.deserialize(raw, c.msgtype) for c, _, raw in
                  reader.messages([c for c in reader.connections if c.topic == "/swarm/forces"])]
        states = {reader.deserialize(raw, c.msgtype).state_name for c, _, raw in
                  reader.messages([c for c in reader.connections if c.topic == "/swarm/status"])}
    assert types["/swarm/forces"] == "swarm_msgs/msg/PayloadForces"
    assert counts["/swarm/forces"] == counts["/swarm/state"] == 501
    assert {"TRANSPORT", "ARRIVED"} <= states
    pushing = [m for m in forces if all(m.gripped) and sum(m.force) > 0]
    assert pushing and all(abs(sum(m.share) - 1.0) < 1e-9 for m in pushing)
    assert (pushing[0].goal.x, pushing[0].goal.y) == (1.2, 0.4)


def test_the_bag_agrees_with_the_offline_loop(transported):
    """The same run in one process (swarm_studies.offline, the launcher's placement and parameters): the same
    transport, tick for tick."""
    from swarm_core import transport
    from swarm_core.payload import preset
    from swarm_sim.config import WorldConfig
    from swarm_studies import offline
    s = json.loads(transported["bag"].with_name("run.summary.json").read_text())
    cfg = WorldConfig(seed=2, publish_odom=True, goal_x=1.2, goal_y=0.4, **transport.TRANSPORT_PHYSICS)
    r = offline.run(preset("peanut"), 6, 50, seed=2, config=cfg, method="potential-refine",
                    params={"transport_start": 25.0})
    o = offline.summary(r)
    for key in ("transport_start_s", "time_to_goal_s", "robots_gripping"):
        assert s[key] == pytest.approx(o[key], abs=1e-9), key
    for key in ("final_goal_distance_m", "rotation_deg", "mean_total_force_n"):
        assert s[key] == pytest.approx(o[key], rel=1e-6, abs=1e-9), key


def test_a_swarm_too_weak_for_its_payload_is_told_and_fails(tmp_path):
    """Two foot-bots (30 N) and the circle (92 N of friction on the transport's ground): the simulator says so on
    /swarm/events at tick 0, the summary prints it, and the run exits 1 (the goal not reached)."""
    from helpers import env_for, fresh_domain
    domain, bag = fresh_domain(), tmp_path / "run.mcap"
    argv = [sys.executable, "-m", "swarm_bringup.launch", "--domain-id", domain, "--quiet", "--shape", "circle",
            "-n", "2", "--goal", "2,0", "--duration", "3", "--record", str(bag)]
    proc = subprocess.run(argv, env=env_for(domain), capture_output=True, text=True, timeout=300)
    assert proc.returncode == 1, proc.stdout[-3000:] + proc.stderr[-2000:]
    s = json.loads(bag.with_name("run.summary.json").read_text())
    weak = [e for e in s["events"] if e["kind"] == "transport_too_weak"]
    assert len(weak) == 1 and weak[0]["tick"] == 0 and "2 foot-bots x 15 N = 30 N" in weak[0]["detail"], s["events"]
    assert "cannot move this payload" in proc.stdout
