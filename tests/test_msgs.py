"""Issue 2: the swarm_msgs interfaces round-trip through rclpy serialization and cross process boundaries."""
import math
import subprocess
import sys
import textwrap

import pytest
from rclpy.serialization import deserialize_message, serialize_message

from helpers import env_for, fresh_domain, stop


def _samples():
    from geometry_msgs.msg import Point, Pose2D
    from swarm_msgs.msg import AgentStatus, RabData, RabReading, RangeAndBearing, SwarmState
    from swarm_msgs.srv import PlanGrasp

    rab = RangeAndBearing()
    rab.header.stamp.sec, rab.header.frame_id = 12, "fb0/base_link"
    rab.readings = [RabReading(sender="fb1", range=0.5, bearing=-1.25, data=[1, 2, 255]),
                    RabReading(sender=RabReading.PAYLOAD_BEACON, range=1.0, bearing=math.pi)]
    status = AgentStatus(robot="fb2", state=AgentStatus.DISPERSE, state_name="DISPERSE", ready=True, cycle=3,
                         contact=True, com_error_estimate=0.01)
    state = SwarmState(tick=7, robots=["fb0", "fb1"], poses=[Pose2D(x=1.0, y=2.0, theta=0.5), Pose2D()],
                       contact=[True, False], failed=[False, True], com_error=0.02, viable=True,
                       stability_margin=0.1, load_shares=[0.6, 0.4])
    data = RabData(data=list(b"hello"))
    req = PlanGrasp.Request(vertices=[Point(x=1.0), Point(y=1.0), Point(x=-1.0)], com=Point(x=0.1),
                            num_robots=3, algorithm="exact", objective="load", max_steps=-4, seed=9,
                            initial_indices=[0, 1, 2], stay_probability=0.2)
    res = PlanGrasp.Response(success=True, message="ok", indices=[0, 2], positions=[Point(x=1.0)], cost=0.5,
                             cost_history=[1.0, 0.5], first_supported_step=-1, steps=2, load_shares=[0.5, 0.5],
                             solve_time=0.01, gap=0.0)
    return [rab, status, state, data, req, res]


@pytest.mark.parametrize("msg", _samples(), ids=lambda m: type(m).__name__)
def test_round_trip(msg):
    back = deserialize_message(serialize_message(msg), type(msg))
    assert back == msg
    assert back is not msg


def test_constants_and_field_comments_installed():
    import pathlib

    from swarm_msgs.msg import AgentStatus, RabReading
    assert RabReading.PAYLOAD_BEACON == "payload"
    assert len({AgentStatus.ALIGN, AgentStatus.APPROACH, AgentStatus.READY, AgentStatus.DISPERSE,
                AgentStatus.WALL_FOLLOW, AgentStatus.DONE, AgentStatus.FAILED}) == 7
    share = pathlib.Path(sys.prefix) / "share" / "swarm_msgs" / "msg" / "RangeAndBearing.msg"
    assert "# one entry per emitter" in share.read_text()


PUB = textwrap.dedent("""
    import sys, time, rclpy
    from swarm_msgs.msg import RangeAndBearing, RabReading
    rclpy.init(); node = rclpy.create_node('pub')
    pub = node.create_publisher(RangeAndBearing, '/fb0/rab', 10)
    end = time.monotonic() + 30
    while pub.get_subscription_count() == 0 and time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)
    # resend until the subscriber reports success: a message right after a match can still be lost
    for i in range(600):
        m = RangeAndBearing(); m.header.stamp.sec = i
        m.readings = [RabReading(sender='fb1', range=0.25, bearing=0.5, data=[7])]
        pub.publish(m); rclpy.spin_once(node, timeout_sec=0.05)
""")

SUB = textwrap.dedent("""
    import sys, rclpy
    from swarm_msgs.msg import RangeAndBearing
    rclpy.init(); node = rclpy.create_node('sub'); got = []
    node.create_subscription(RangeAndBearing, '/fb0/rab', got.append, 10)
    while not got: rclpy.spin_once(node, timeout_sec=0.1)
    r = got[0].readings[0]
    print('GOT', r.sender, r.range, r.bearing, list(r.data), flush=True)
""")


@pytest.mark.ros
def test_pub_sub_across_processes():
    domain = fresh_domain()
    pub = subprocess.Popen([sys.executable, "-c", PUB], env=env_for(domain), stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
    try:
        out = subprocess.run([sys.executable, "-c", SUB], env=env_for(domain), capture_output=True, text=True,
                             timeout=60)
    finally:
        stop(pub)
    assert "GOT fb1 0.25 0.5 [7]" in out.stdout, out.stdout + out.stderr


SERVER = textwrap.dedent("""
    import rclpy
    from swarm_msgs.srv import PlanGrasp
    rclpy.init(); node = rclpy.create_node('server')
    def cb(req, res):
        res.success = True; res.message = f'{len(req.vertices)} vertices, {req.num_robots} robots'
        res.indices = list(range(req.num_robots)); return res
    node.create_service(PlanGrasp, '/plan_grasp', cb)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
""")


def test_service_across_processes(ros_context):
    import rclpy
    from geometry_msgs.msg import Point
    from swarm_msgs.srv import PlanGrasp
    domain = fresh_domain()
    server = subprocess.Popen([sys.executable, "-c", SERVER], env=env_for(domain), stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True)
    ctx = rclpy.Context()
    try:
        ctx.init(domain_id=int(domain))
        node = rclpy.create_node("client", context=ctx)
        from swarm_ros_util import call_service
        cli = node.create_client(PlanGrasp, "/plan_grasp")
        req = PlanGrasp.Request(vertices=[Point(x=1.0), Point(y=1.0), Point(x=-1.0), Point(y=-1.0)], num_robots=3)
        ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        res, why = call_service(cli, req, ex, timeout=30, wait=30)
        assert res is not None and res.success, why
        assert res.message == "4 vertices, 3 robots" and list(res.indices) == [0, 1, 2]
        ex.shutdown()
        node.destroy_node()
    finally:
        ctx.try_shutdown()
        stop(server)
