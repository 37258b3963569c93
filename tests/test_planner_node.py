"""The /plan_grasp service over DDS: answers from another process, bad requests answered, long solves don't block."""
import json
import subprocess
import sys
import time

import pytest

from helpers import env_for, fresh_domain, stop

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def planner():
    domain = fresh_domain()
    proc = subprocess.Popen([sys.executable, "-m", "oddrugs_planner.node"], env=env_for(domain),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    yield domain, proc
    stop(proc)


def swarm_plan(domain, *args, timeout=90):
    return subprocess.run([sys.executable, "-m", "oddrugs_planner.cli", *args], env=env_for(domain),
                          capture_output=True, text=True, timeout=timeout)


def test_cli_json_answer_from_the_service(planner, tmp_path):
    domain, _ = planner
    png = tmp_path / "plan.png"
    out = swarm_plan(domain, "--reference", "circle", "-n", "5", "--algorithm", "exact", "--json",
                     "--plot", str(png), "--wait", "30")
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout.strip().splitlines()[-1])
    for key in ("success", "message", "algorithm", "objective", "indices", "positions", "cost", "supported", "gap",
                "steps", "load_shares", "solve_time_s"):
        assert key in d
    assert d["success"] and d["algorithm"] == "exact" and d["gap"] == 0.0
    assert d["cost"] == pytest.approx(0.001, abs=5e-6)
    assert len(d["positions"]) == 5 and all(len(p) == 2 for p in d["positions"])
    assert png.stat().st_size > 10_000


@pytest.mark.parametrize("source", ["shape", "file"])
def test_cli_default_plan_is_executable_by_foot_bots(planner, tmp_path, source):
    """The issue's check: default options give robot centres 2R + 1 cm apart, on the grown outline, no overlap."""
    import numpy as np
    import shapely

    from swarm_core import footbot
    from swarm_core.payload import load_payload_file, preset
    domain, _ = planner
    if source == "shape":
        args, payload = ["--shape", "cross"], preset("cross")
    else:
        f = tmp_path / "l.yaml"
        f.write_text("vertices: [[0, 0], [1.2, 0], [1.2, 0.4], [0.4, 0.4], [0.4, 1.0], [0, 1.0]]\ncom: [0.35, 0.3]\n")
        args, payload = ["--payload", str(f)], load_payload_file(f)
    out = swarm_plan(domain, *args, "--robots", "10", "--json", "--wait", "30")
    assert out.returncode == 0, out.stdout + out.stderr
    d = json.loads(out.stdout.strip().splitlines()[-1])
    p = np.asarray(d["positions"])
    assert len(p) == 10 and len(d["contacts"]) == 10
    gaps = np.hypot(*(p[:, None] - p[None]).transpose(2, 0, 1))[np.triu_indices(10, 1)]
    assert gaps.min() >= 2 * footbot.RADIUS + 0.01 - 1e-9
    dist = shapely.distance(payload.polygon, shapely.points(p))
    assert np.all(dist >= footbot.RADIUS) and np.all(np.abs(dist - footbot.RADIUS - 0.01) <= 1e-3)


def test_cli_bad_arguments_are_one_line(planner):
    domain, _ = planner
    for args, reason in ((["--spacing", "-1"], "--spacing must be a non-negative number"),
                         (["--algorithm", "astar"], "invalid choice"),
                         (["--robots", "0"], "--robots must be at least 1")):
        out = swarm_plan(domain, *args)
        assert out.returncode == 2 and reason in out.stderr and "Traceback" not in out.stderr, out.stderr


def test_cli_sigint_is_one_line_and_130(planner):
    import signal
    domain, _ = planner
    proc = subprocess.Popen([sys.executable, "-m", "oddrugs_planner.cli", "--reference", "circle", "-n", "20",
                             "--algorithm", "oddrugs", "--steps", "1000000", "--time-limit", "60", "--wait", "30"],
                            env=env_for(domain), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # wait until the request is on its way: the client's node is in the graph
    import rclpy
    ctx = rclpy.Context()
    ctx.init(domain_id=int(domain))
    node = rclpy.create_node("sigint_watcher", context=ctx)
    try:
        assert node.wait_for_node("/swarm_plan_client", timeout=60), "swarm-plan never joined the graph"
    finally:
        node.destroy_node()
        ctx.try_shutdown()
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 130 and "SIGINT" in err and "Traceback" not in err, err


def test_bad_requests_answered_and_node_keeps_serving(planner, ros_context):
    import rclpy
    from geometry_msgs.msg import Point
    from swarm_msgs.srv import PlanGrasp
    domain, proc = planner
    ctx = rclpy.Context()
    ctx.init(domain_id=int(domain))
    node = rclpy.create_node("tester", context=ctx)
    ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    cli = node.create_client(PlanGrasp, "/plan_grasp")
    from swarm_ros_util import call_service
    first, why = call_service(cli, PlanGrasp.Request(vertices=[Point(x=0.0), Point(x=1.0), Point(y=1.0)], num_robots=1),
                              ex, timeout=30, wait=30)
    assert first is not None, why                            # discovery done both ways: plain calls from here on

    def call(**kw):
        req = PlanGrasp.Request()
        req.vertices = [Point(x=float(x), y=float(y)) for x, y in kw.pop("v", [(0, 0), (1, 0), (1, 1), (0, 1)])]
        req.com = kw.pop("com", Point(x=0.5, y=0.5))
        req.grasp = kw.pop("grasp", "vertices")              # the abstract setting, unless a case says otherwise
        for k, val in kw.items():
            setattr(req, k, val)
        fut = cli.call_async(req)
        ex.spin_until_future_complete(fut, timeout_sec=60)
        assert fut.done(), f"no answer to {req.num_robots} robots, {len(req.vertices)} vertices"
        return fut.result()

    cases = [
        (dict(v=[(0, 0), (1, 0)], num_robots=1), "at least 3 vertices"),
        (dict(v=[(0, 0), (1, 0), (float("nan"), 1)], num_robots=1), "not finite"),
        (dict(v=[(0, 0), (1, 1), (1, 0), (0, 1)], num_robots=2), "not a simple polygon"),
        (dict(num_robots=7), "more robots"),
        (dict(num_robots=40, grasp="footbot"), "do not fit"),
        (dict(num_robots=3, grasp="footbot", clearance=-0.01), "clearance must be a non-negative"),
        (dict(num_robots=3, grasp="hover"), "unknown grasp"),
        (dict(num_robots=0), "at least 1"),
        (dict(num_robots=2, algorithm="dijkstra"), "unknown algorithm"),
        (dict(num_robots=2, objective="fast"), "unknown objective"),
        (dict(num_robots=2, max_steps=-5), "must not be negative"),
        (dict(v=[(i, 0.001 * i * i) for i in range(3000)], num_robots=2), "too many vertices"),
    ]
    try:
        for kw, reason in cases:
            res = call(**kw)
            assert not res.success and reason in res.message, (kw, res.message)
            assert proc.poll() is None, "the planner died on a bad request"
        # CoM outside: answered, says it cannot be supported
        outside = call(num_robots=3, algorithm="exact", com=Point(x=3.0, y=3.0))
        assert outside.success and not outside.supported and "outside" in outside.message
        # a long solve does not freeze the node: a quick call made meanwhile is answered first
        import numpy as np
        a = np.arange(400) * 2 * np.pi / 400
        big = [(float(np.cos(t)), float(np.sin(t))) for t in a]
        slow_req = PlanGrasp.Request(vertices=[Point(x=x, y=y) for x, y in big], num_robots=3, max_steps=200000,
                                     com=Point(x=0.01, y=0.0), grasp="vertices")
        # wait until the planner has received it (service introspection announces every request it receives)
        from service_msgs.msg import ServiceEventInfo
        received = []                                 # sizes of the requests the planner announced receiving
        node.create_subscription(PlanGrasp.Event, "/plan_grasp/_service_event",
                                 lambda e: received.append(len(e.request[0].vertices))
                                 if e.info.event_type == ServiceEventInfo.REQUEST_RECEIVED and len(e.request) else None,
                                 100)
        # the event path works once an event of a probe request has arrived (a sample right after a match can be
        # lost): probe until then
        deadline = time.monotonic() + 30
        while not received and time.monotonic() < deadline:
            call(num_robots=1)
            ex.spin_once(timeout_sec=0.1)
        assert received, "no service event ever arrived"
        slow = cli.call_async(slow_req)
        while 400 not in received and time.monotonic() < deadline + 30:
            ex.spin_once(timeout_sec=0.1)
        received = [n for n in received if n == 400]
        assert received, "the planner never received the long request"
        quick = call(num_robots=2, algorithm="exact")
        assert quick.success
        assert not slow.done(), "the long request was answered before the quick one made after it"
        ex.spin_until_future_complete(slow, timeout_sec=120)
        assert slow.result().success and slow.result().steps > 10000
    finally:
        ex.shutdown()
        node.destroy_node()
        ctx.try_shutdown()


def test_no_planner_says_how_to_start_one():
    out = swarm_plan(fresh_domain(), "--shape", "square", "-n", "3", "--wait", "1")
    assert out.returncode == 3
    assert "swarm-planner" in out.stderr and "--spawn" in out.stderr
