"""The seams of the code: sensor and actuator units (both wire paths give the same values), the state enumeration
(from AgentStatus.msg), the method registry (one source for the agent, the launcher and the experiments), the
launcher's composition, installed parameter files and relative topic names."""
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from swarm_msgs.msg import AgentStatus

from swarm_agent import methods
from swarm_agent.controller import Params, Sensors
from swarm_agent.states import State
from swarm_core import actuators, sensors
from swarm_core.payload import preset
from swarm_sim.config import WorldConfig
from swarm_sim.placement import initial_poses
from swarm_sim.world import World

STAMP = (7, 100000000)


def sensed_world(publish_odom=True):
    p = preset("square")
    names = ["fb0", "fb1", "fb2"]
    return World(p, names, initial_poses(p, 3, "ring", 4), WorldConfig(publish_odom=publish_odom)).sense()


@pytest.mark.parametrize("unit", sensors.UNITS, ids=lambda u: u.NAME)
def test_sensor_unit_gives_the_controller_the_same_value_on_both_wire_paths(unit):
    from rclpy.serialization import serialize_message
    s = sensed_world()
    for i, reading in enumerate(s.readings[unit.NAME]):
        raw_stamp, raw = unit.decode(unit.encode(STAMP, f"fb{i}", reading))
        obj_stamp, obj = unit.from_message(unit.to_message(STAMP, f"fb{i}", reading))
        assert raw_stamp == obj_stamp == STAMP
        # the serialized bytes are the ones rclpy would send for the message object (same length, same decode)
        assert len(unit.encode(STAMP, f"fb{i}", reading)) == len(serialize_message(unit.to_message(STAMP, f"fb{i}",
                                                                                                     reading)))
        expected = unit.value(reading)
        if unit is sensors.proximity:                       # the wire carries float32
            assert raw == obj == pytest.approx(np.float32(expected).tolist(), abs=0)
        elif unit is sensors.positioning:
            assert raw == pytest.approx(obj) and raw == pytest.approx(expected, abs=1e-12)
        else:
            assert raw == obj == expected


@pytest.mark.parametrize("unit, value", [(actuators.wheels, (0.07, -0.4)), (actuators.rab_emitter, b"S\x03\x00\x01"),
                                         (actuators.actuation, (0.07, -0.4, b"S\x03\x00\x01", True)),
                                         (actuators.actuation, (0.0, 0.0, b"", False))],
                         ids=lambda x: getattr(x, "NAME", ""))
def test_actuator_unit_round_trips_on_both_wire_paths(unit, value):
    assert unit.decode(unit.encode(STAMP, "fb3", value)) == (STAMP, value)
    assert unit.from_message(unit.to_message(STAMP, "fb3", value)) == (STAMP, value)


def test_every_unit_fills_a_field_of_the_controller_sensors():
    fields = set(Sensors.__dataclass_fields__)
    assert {u.FIELD for u in sensors.UNITS} <= fields
    assert set(WorldConfig.__dataclass_fields__) >= set(sensors.settings())


def test_positioning_runs_only_when_enabled():
    assert "odom" in sensed_world(True).readings and "odom" not in sensed_world(False).readings


def test_states_are_the_constants_of_agent_status():
    generated = {n: getattr(AgentStatus, n) for n in dir(AgentStatus) if n.isupper() and n != "SLOT_TYPES"}
    assert {s.name: s.value for s in State} == generated
    for m in methods.METHODS.values():                     # every state has a handler, in every method
        assert set(m.controller("fb0", m.params_with())._handlers) == set(State), m.name


def test_a_new_method_is_one_module_and_one_entry(monkeypatch):
    """The newcomer's path for a new behaviour: one family (its module would hold just this class and its parameter
    group) and one registry entry listing it; the agent, the launcher and the offline loop need nothing else."""
    from swarm_agent.controller import FAMILIES
    from swarm_agent.controller.behaviour import Behaviour
    from swarm_studies import offline

    class CircleWhenDone(Behaviour):          # in DONE, keep sliding counter-clockwise along the payload
        NAME = "circle"
        HANDLERS = {State.DONE: "on_done"}

        def on_done(self, v):
            if v.surface is None:
                return 0.0, 0.0
            return self.c.motion.slide(1, 0.02, v.rays, v.surface)

    monkeypatch.setitem(methods.METHODS, "circle", methods.Method("circle", "slides round in DONE",
                                                                  params={"loops": 0},
                                                                  families=(*FAMILIES, CircleWhenDone)))
    touching = [0.0] * 24
    touching[6] = 0.9                            # the payload on the left
    for name, moves in (("potential", False), ("circle", True)):
        m = methods.get(name)
        c = m.controller("fb0", m.params_with({"loops": 0}))
        c.enter(State.DONE, 0.0)
        left, right = c.step(Sensors(0.1, touching, []))
        assert (left + right > 0.0) is moves, name
    ends = {}
    for name in ("potential", "circle"):
        r = offline.run(preset("square"), 3, 40.0, placement="near", method=name, params={"loops": 0})
        assert all(c.state == State.DONE for c in r.controllers), name
        ends[name] = r.world.poses()[:, :2]
    assert np.abs(ends["circle"] - ends["potential"]).max() > 0.05     # the DONE robots slid on


def test_a_new_payload_preset_and_fault_kind_are_one_function_and_one_entry_each(monkeypatch):
    """The newcomer's path for a preset (an outline function, one entry in PRESETS) and for a fault kind (its
    effect on the world, one entry in faults.KINDS): parsing, the offline loop and the simulator's loop take them."""
    from swarm_core import payload
    from swarm_sim import faults
    from swarm_studies import offline

    monkeypatch.setitem(payload.PRESETS, "triangle", lambda: [[0.6, 0.0], [-0.3, 0.52], [-0.3, -0.52]])

    def freeze_all(world, f):                      # a dummy kind: every sensor of the robot freezes at once
        for unit in ("proximity", "rab"):
            world.set_sensor_fault(f.robot, unit, "freeze")
    monkeypatch.setitem(faults.KINDS, "numb", faults.Kind("numb", freeze_all))

    p = preset("triangle")
    assert p.name == "triangle" and abs(p.area - 0.9 * 1.04 / 2) < 1e-9
    r = offline.run(p, 3, 3.0, placement="ring", fault_specs=["fb1:numb@1"])
    w = r.world
    assert ((1, "proximity") in w.sensor_faults and (1, "rab") in w.sensor_faults and not w.failed[1])


SENSOR_DUMMY = """
import types, math
from swarm_core import sensors
compass = types.ModuleType("compass")        # a dummy unit: the robot's heading, as one float
compass.NAME, compass.FIELD, compass.OPTIONAL, compass.ABSENT = "compass", "heading", True, None
compass.MSG_TYPE = "std_msgs/msg/Float64"
compass.SETTINGS = {"compass_on": (True, "run the compass")}
compass.enabled = lambda cfg: bool(cfg.compass_on)
compass.simulate = lambda scene, cfg, rng: [float(a) for a in scene.poses[:, 2]]
compass.value = float
compass.dropped = lambda cfg: None
sensors.UNITS = (*sensors.UNITS, compass)    # its line in UNITS (before anything reads them)
sensors.BY_NAME[compass.NAME] = compass
from swarm_agent.controller import Controller, Sensors
from swarm_core.payload import preset
from swarm_studies import offline
seen = []
step = Controller.step
Controller.step = lambda self, s: (seen.append(s.heading), step(self, s))[1]
r = offline.run(preset("square"), 2, 1.0, placement="ring")
assert len(seen) == 20 and all(isinstance(h, float) for h in seen), seen[:3]
assert abs(seen[-1] - r.world.poses()[1, 2]) < 0.5
print("ok", Sensors.__dataclass_fields__["heading"].default)
"""


def test_a_new_sensor_is_one_module_and_one_line_in_units():
    """A sensor unit registered in sensors.UNITS: the world simulates it (its settings are world settings), the
    controller's Sensors has its field, and the offline loop feeds it (in a fresh process, as at import)."""
    out = subprocess.run([sys.executable, "-c", SENSOR_DUMMY], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.strip() == "ok None", out.stdout + out.stderr


def test_method_registry_is_what_every_tool_offers():
    from swarm_bringup import launch
    from swarm_studies import experiments
    choices = next(a.choices for a in launch.build_parser()._actions if a.dest == "method")
    assert tuple(choices) == methods.NAMES == experiments.METHODS
    assert methods.get("potential-refine").params_with() == Params(
        refine=True, loops=0, ghosts=True, relay=True, detour=True, refine_room=0.1, refine_push=True,
        refine_max_speed=0.06, ready_timeout=10.0)
    assert methods.get("potential-refine").needs_odometry and not methods.get("potential").needs_odometry
    assert methods.get("potential-refine").params_with({"loops": 2}).loops == 2      # explicit settings win
    assert methods.get("hybrid").needs_plan and methods.get("hybrid").needs_odometry
    with pytest.raises(ValueError, match="unknown method 'slide'"):
        methods.get("slide")


def test_composition_writes_every_node_parameter_once(tmp_path):
    import yaml

    from swarm_bringup import composition, launch
    opts = launch.build_parser().parse_args(["--shape", "square", "-n", "3", "--method", "hybrid"])
    p = preset("square")
    poses = initial_poses(p, 3, "cluster", 0)
    goals = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])
    params = composition.parameters(opts, ["fb0", "fb1", "fb2"], p, poses, goals, recording=True, metadata="{}")
    f = yaml.safe_load(composition.write_parameters(params, tmp_path / "p.yaml").read_text())
    assert f["swarm_sim"]["ros__parameters"]["initial_poses"] == poses.reshape(-1).tolist()   # exact round trip
    assert f["swarm_sim"]["ros__parameters"]["publish_odom"] is True
    assert f["/**/agent"]["ros__parameters"]["method"] == "hybrid"
    assert f["/**/agent"]["ros__parameters"]["use_sim_time"] is False     # agents keep time from their input stamps
    assert f["oddrugs_planner"]["ros__parameters"]["use_sim_time"] is False   # it keeps no time: no /clock for it
    assert f["swarm_sim"]["ros__parameters"]["use_sim_time"] is False     # it is the clock: not a reader of it
    assert f["/fb2/agent"]["ros__parameters"]["goal"] == [-1.0, 0.0]
    assert f["recorder"]["ros__parameters"]["metadata"] == "{}"
    groups = composition.agent_groups(["fb0", "fb1", "fb2"], 2)
    assert [g.args for g in groups] == [["--robots", "fb0,fb1"], ["--robots", "fb2"]]
    assert [g.name for g in composition.agent_groups([f"fb{i}" for i in range(200)], 100)] == \
        ["agent-fb0..fb99", "agent-fb100..fb199"]                  # log file names stay short


def test_installed_parameter_files_are_found_by_name_and_name_real_parameters():

    from swarm_bringup.config import ConfigFileError, installed, resolve_params
    assert set(installed()) == {"agent", "sim", "noisy"}
    assert resolve_params("noisy") == resolve_params("noisy.yaml") == installed()["noisy"]
    with pytest.raises(ConfigFileError, match="no such file"):
        resolve_params("noisey")
    for name in ("agent", "sim", "noisy"):          # each is a valid parameter file of this graph
        from swarm_bringup.parameters import validate_file
        validate_file(installed()[name])


def test_agent_keeps_time_from_its_input_stamps(ros_context):
    """No /clock anywhere: an agent fed sensor messages stamped 1000.0 s, 1000.1 s, ... answers every tick with that
    tick's stamp and beats its heartbeat every status_period (1 s) of those stamps; it has no /clock subscription."""
    import time

    import rclpy
    from rclpy.parameter import Parameter
    from rclpy.task import Future

    from swarm_agent.node import AgentNode
    from swarm_core.units import s_to_stamp, stamp_to_s
    from swarm_ros_util import RELIABLE, Outlet, subscribe
    agent = AgentNode("fb6", parameter_overrides=[Parameter("use_sim_time", value=False)])
    feeder = rclpy.create_node("feeder")
    ex = rclpy.executors.SingleThreadedExecutor()
    ex.add_node(agent)
    ex.add_node(feeder)
    world = World(preset("square"), ["fb6"], initial_poses(preset("square"), 1, "ring", 0))
    outlets = [(u, Outlet(feeder, u, f"/fb6/{u.NAME}", raw=True)) for u in (sensors.proximity,
                                                                             sensors.range_and_bearing)]
    answers, beats = [], []
    subscribe(feeder, actuators.actuation, "/fb6/actuation", lambda stamp, v: answers.append(stamp), raw=True)
    feeder.create_subscription(AgentStatus, "/swarm/status",
                               lambda m: beats.append(stamp_to_s(m.header.stamp.sec, m.header.stamp.nanosec)),
                               RELIABLE)
    try:
        end = time.monotonic() + 10
        while any(o.get_subscription_count() == 0 for _, o in outlets) and time.monotonic() < end:
            ex.spin_until_future_complete(Future(), timeout_sec=0.05)
        stamps = [s_to_stamp(1000.0 + k * 0.1) for k in range(25)]
        for k, stamp in enumerate(stamps):
            sensed = world.sense()
            for u, o in outlets:
                o.publish(stamp, "fb6", sensed.readings[u.NAME][0])
            end = time.monotonic() + 5
            while len(answers) <= k and time.monotonic() < end:
                ex.spin_once(timeout_sec=0.05)
            assert len(answers) == k + 1, f"no answer to tick {k}"
        end = time.monotonic() + 2
        while (not beats or beats[-1] < 1002.0 - 1e-6) and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
        subs = {s.topic_name for s in agent.subscriptions}
    finally:
        ex.shutdown()
        agent.destroy_node()
        feeder.destroy_node()
    assert answers == stamps
    assert {1000.0, 1001.0, 1002.0} <= {round(b, 6) for b in beats}
    assert set(beats) <= {stamp_to_s(*s) for s in stamps}
    assert "/clock" not in subs


def test_agent_topics_are_relative_so_remapping_works(ros_context):
    from swarm_agent.node import AgentNode
    node = AgentNode("fb4", cli_args=["--ros-args", "-r", "proximity:=ring"])
    try:
        subs = {s.topic_name for s in node.subscriptions}
        pubs = {p.topic_name for p in node.publishers}
    finally:
        node.destroy_node()
    assert subs == {"/fb4/ring", "/fb4/rab"}
    assert {"/fb4/actuation", "/swarm/status"} <= pubs and "/fb4/cmd_vel" not in pubs


def test_agent_method_parameter_sets_its_defaults(ros_context):
    from rclpy.parameter import Parameter

    from swarm_agent.node import AgentNode
    node = AgentNode("fb5", parameter_overrides=[Parameter("method", value="potential-refine")])
    try:
        assert node.controller.p.refine and node.controller.p.loops == 0
        assert math.isclose(node.controller.p.a, Params().a)
    finally:
        node.destroy_node()


def test_agents_are_composed_one_process_per_core_by_default():
    import argparse

    from swarm_bringup.launch import agents_per_process
    ask = lambda n, k="auto": agents_per_process(argparse.Namespace(agents_per_process=k, robots=n), cores=2)  # noqa: E731
    assert [ask(n) for n in (1, 3, 10, 50, 200)] == [1, 2, 5, 25, 100]
    assert ask(50, "1") == 1 and ask(10, "4") == 4


def test_large_swarms_get_a_scaled_payload_whose_beacon_reaches_them():
    from oddrugs_planner import grasp
    from swarm_core.payload import beacon_range_for, scaled
    cross = preset("cross")
    for n in (50, 100, 200):
        s = grasp.scale_to_fit(cross.vertices, n)
        assert grasp.fit_count(cross.vertices * s) >= 1.25 * n > grasp.fit_count(cross.vertices * (s - 0.5))
        big = preset("cross", scale=s)
        assert big.name == f"cross-x{s:g}" and np.allclose(big.com, cross.com * s)
        reach = np.hypot(*(big.vertices - big.com).T).max()
        assert beacon_range_for(big, 3.0) >= reach + 3.0 - 1e-9       # heard from anywhere near the rim
    # an 80-robot cluster round a user's payload starts deeper than the rim plus 3 m: its back rows hear it too
    from swarm_core.payload import load_payload_file
    from swarm_sim.placement import initial_poses
    tray = scaled(load_payload_file(Path(__file__).parents[1] / "examples" / "payloads" / "convex.yaml"), 2.5)
    starts = initial_poses(tray, 80, "cluster", 0)
    far = np.hypot(*(starts[:, :2] - tray.com).T).max()
    assert beacon_range_for(tray, 3.0) < far < beacon_range_for(tray, 3.0, starts)
    assert scaled(cross, 1.0) is cross
    with pytest.raises(ValueError, match="positive"):
        scaled(cross, 0.0)


def test_past_32_participants_the_run_gets_a_loopback_discovery_profile(tmp_path):
    import xml.etree.ElementTree as ET

    from swarm_bringup import dds
    assert dds.environment(32, "LOCALHOST", tmp_path, environ={}) == {}
    assert dds.environment(205, "SUBNET", tmp_path, environ={}) == {}
    assert dds.environment(205, "LOCALHOST", tmp_path, environ={"FASTRTPS_DEFAULT_PROFILES_FILE": "mine.xml"}) == {}
    env = dds.environment(205, "LOCALHOST", tmp_path, environ={})
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SUBNET"
    ns = {"d": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}
    root = ET.parse(env["FASTRTPS_DEFAULT_PROFILES_FILE"]).getroot()
    assert int(root.find(".//d:maxInitialPeersRange", ns).text) >= 205
    assert [a.text for a in root.findall(".//d:address", ns)] == ["127.0.0.1", "127.0.0.1"]   # loopback only
    assert root.find(".//d:useBuiltinTransports", ns).text == "false"


def test_a_big_swarms_ticks_get_a_shared_memory_segment_that_holds_them(tmp_path):
    """Past ~104 robots a tick's readings outgrow Fast DDS's 512 kB shared-memory segment (the bundles were repaired
    late: lockstep stalls): the run gets a profile with a segment of four ticks' bytes beside loopback UDP, and
    nothing changes for smaller runs, a user's own profile or more than 32 participants (the loopback profile)."""
    import xml.etree.ElementTree as ET

    from swarm_bringup import dds
    assert dds.environment(7, "LOCALHOST", tmp_path, environ={}, robots=100) == {}
    assert dds.environment(7, "LOCALHOST", tmp_path, environ={"FASTDDS_DEFAULT_PROFILES_FILE": "m.xml"}, robots=200) == {}
    assert dds.environment(7, "SUBNET", tmp_path, environ={}, robots=200) == {}
    assert dds.shm_segment(200) >= 4 * 200 * 200 * dds.READING_BYTES and dds.shm_segment(5000) == dds.SHM_MAX
    env = dds.environment(7, "LOCALHOST", tmp_path, environ={}, robots=200)
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SUBNET"
    ns = {"d": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}
    root = ET.parse(env["FASTRTPS_DEFAULT_PROFILES_FILE"]).getroot()
    kinds = {d.find("d:transport_id", ns).text: d.find("d:type", ns).text
             for d in root.findall(".//d:transport_descriptor", ns)}
    assert kinds == {"swarm_shm": "SHM", "swarm_loopback": "UDPv4"}
    assert int(root.find(".//d:segment_size", ns).text) == dds.shm_segment(200)
    assert [a.text for a in root.findall(".//d:address", ns)] == ["127.0.0.1", "127.0.0.1"]   # loopback only
    assert [t.text for t in root.findall(".//d:userTransports/d:transport_id", ns)] == ["swarm_shm", "swarm_loopback"]
    assert root.find(".//d:useBuiltinTransports", ns).text == "false"
    big = ET.parse(dds.environment(205, "LOCALHOST", tmp_path, environ={}, robots=200)["FASTRTPS_DEFAULT_PROFILES_FILE"])
    assert big.getroot().find(".//d:segment_size", ns) is None          # past 32 participants: no shared memory


def test_the_launcher_scales_the_payload_only_when_the_swarm_does_not_fit():
    from oddrugs_planner import grasp
    from swarm_bringup import launch
    for n, scaled_up in ((10, False), (30, True)):
        opts = launch.build_parser().parse_args(["-n", str(n), "--no-record"])
        launch.validate(opts)
        assert (opts.scale_factor > 1.0) == scaled_up
        assert grasp.fit_count(launch.launch_payload(opts).vertices) >= n
