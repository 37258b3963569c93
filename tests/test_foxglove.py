"""What a viewer sees: the scene (pure), and the Foxglove live view of a launch and of a bag, through a real
WebSocket client speaking Foxglove's protocol (subscribe to a channel, receive and decode its CDR messages)."""
import json
import math
import socket
import struct
import subprocess
import sys

import numpy as np
import pytest

from helpers import env_for, fresh_domain, wait_until
from swarm_core import footbot
from swarm_sim import scene


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Viewer:
    """A minimal Foxglove WebSocket client: learns the advertised channels, subscribes, returns messages."""

    def __init__(self, port, timeout=60.0):
        from websockets.sync.client import connect
        self._cm = connect(f"ws://127.0.0.1:{port}", subprotocols=["foxglove.sdk.v1"], open_timeout=timeout)
        self.ws = self._cm.__enter__()
        self.channels, self.subs, self.timeout, self.retries = {}, {}, timeout, 0

    def _read(self):
        m = self.ws.recv(timeout=self.timeout)
        if isinstance(m, str):
            d = json.loads(m)
            if d.get("op") == "advertise":
                self.channels.update({c["topic"]: c for c in d["channels"]})
            elif d.get("op") == "status" and d.get("message", "").startswith("Unknown channel ID: "):
                # the SDK can advertise a channel a moment before it takes subscriptions to it: ask again
                cid = int(d["message"].rsplit(" ", 1)[1])
                self.retries += 1
                if self.retries <= 20:
                    self._subscribe([t for t, c in self.channels.items() if c["id"] == cid])
            return None
        op, sub, stamp = struct.unpack_from("<BIQ", m)
        return (self.subs[sub], stamp, m[13:]) if op == 1 and sub in self.subs else None

    def subscribe(self, *topics):
        while not all(t in self.channels for t in topics):
            self._read()
        self._subscribe(topics)

    def _subscribe(self, topics):
        subs = []
        for t in topics:
            sid = len(self.subs) + 1
            self.subs[sid] = t
            subs.append({"id": sid, "channelId": self.channels[t]["id"]})
        self.ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))

    def firsts(self, topics):
        """The first message received on each of ``topics`` (after subscribing), in one pass over what arrives (a
        message of one topic is never thrown away while waiting for another): {topic: (log time, CDR bytes)}."""
        out = {}
        while set(topics) - out.keys():
            got = self._read()
            if got and got[0] in topics and got[0] not in out:
                out[got[0]] = (got[1], got[2])
        return out

    def close(self):
        self._cm.__exit__(None, None, None)


def connect(port, proc, timeout=60.0):
    """A Viewer on ``port`` once its server listens (the process opens it a moment after it starts); None if the
    process ended first or the time ran out."""
    box = {}

    def attempt():
        try:
            box["v"] = Viewer(port)
            return True
        except OSError:
            return proc.poll() is not None
    wait_until(attempt, timeout, step=0.1)
    return box.get("v")


def watch(cmd, topics, env=None, end_timeout=120.0):
    """Start ``cmd`` (a process that serves Foxglove on the port it is given), connect a Viewer, subscribe to
    ``topics`` and take the first message of each; then let the process end. -> ({topic: CDR bytes}, output, exit)."""
    port = int(cmd[cmd.index("--foxglove") + 1])
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        viewer = connect(port, proc)
        assert viewer is not None, proc.stdout.read() if proc.poll() is not None else "no server"
        viewer.subscribe(*topics)
        got = {t: m[1] for t, m in viewer.firsts(topics).items()}
        viewer.close()
        out, _ = proc.communicate(timeout=end_timeout)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return got, out, proc.returncode


def decode(topic_type, data):
    from rclpy.serialization import deserialize_message
    return deserialize_message(data, topic_type)


# ---- the scene, pure ------------------------------------------------------------------------------------------------
def test_the_scene_draws_every_robot_the_payload_and_the_support():
    poses = np.array([[0.5, 0.0, 0.0], [-0.3, 0.4, 1.0], [-0.3, -0.4, -1.0], [2.0, 2.0, 0.5]])
    outline = np.array([[0.3, 0.3], [-0.3, 0.3], [-0.3, -0.3], [0.3, -0.3]])
    ms = scene.markers(["fb0", "fb1", "fb2", "fb3"], poses, [True, True, True, False], [False, False, False, True],
                       outline, (0.0, 0.0), {"fb0": "DISPERSE", "fb1": "READY"}, slots=[(1.0, 1.0)])
    by = {}
    for m in ms:
        by.setdefault(m.ns, []).append(m)
    assert [m.text for m in by["names"]] == ["fb0", "fb1", "fb2", "fb3"]
    discs = by["robots"]
    assert [(m.x, m.y) for m in discs] == [tuple(p[:2]) for p in poses]
    assert discs[0].scale[0] == pytest.approx(2 * footbot.RADIUS)
    assert discs[0].color == scene.STATE_COLORS["DISPERSE"] and discs[1].color == scene.STATE_COLORS["READY"]
    assert discs[2].color[:3] == scene.UNKNOWN[:3] and discs[3].color[:3] == scene.FAILED_ROBOT[:3]
    assert discs[3].color[3] < 1                                     # not in contact: lighter
    payload = by["payload"][0].points
    assert payload[0] == payload[-1] and len(payload) == 5           # closed outline
    support = {p[:2] for p in by["support"][0].points}
    assert support == {tuple(p[:2]) for p in poses[:3]}              # the three live robots in contact
    (c,) = by["centroid"]
    assert (c.x, c.y) == pytest.approx(tuple(poses[:3, :2].mean(axis=0)))
    tip = by["headings"][1].points[1]
    assert math.atan2(tip[1] - poses[1, 1], tip[0] - poses[1, 0]) == pytest.approx(1.0)
    assert len(by["slots"]) == 1


def test_the_transforms_put_every_robot_and_the_payload_in_world():
    tf = scene.tf_transforms((3, 0), ["fb0", "fb1"], [[1.0, 2.0, math.pi / 2], [0.0, -1.0, 0.0]], (0.1, 0.2, 0.3))
    assert [(p, c) for _, p, c, _, _ in tf] == [("world", "fb0/base_link"), ("world", "fb1/base_link"),
                                                 ("world", "payload")]
    _, _, _, xyz, q = tf[0]
    assert xyz == (1.0, 2.0, 0.0) and q == pytest.approx((0, 0, math.sqrt(0.5), math.sqrt(0.5)))
    (st,) = scene.static_transforms((0, 0), (0.05, -0.02))
    assert st[1:4] == ("payload", "payload/com", (0.05, -0.02, 0.0))


def test_a_viewer_the_run_waits_for_is_one_the_simulator_waits_to_know():
    """With --foxglove and --wait-subscribers 1 the simulator holds tick 0 until it knows the bridge as a reader of
    every scene topic (its own view: a reader that has seen the publisher can still be unknown to it, and what is
    published meanwhile is lost); without the wait, or without the viewer, it waits for no viewer."""
    from swarm_bringup import composition, launch
    from swarm_core import run
    from swarm_core.payload import preset

    def sim(*args):
        o = launch.build_parser().parse_args(["-n", "3", *args])
        launch.validate(o)
        return composition.parameters(o, run.robot_names(3), preset("cross"), np.zeros((3, 3)), None, False)["swarm_sim"]
    assert sim("--foxglove", "0", "--wait-subscribers", "1")["wait_for_viewers"] == ["foxglove_view"]
    assert "wait_for_viewers" not in sim("--foxglove", "0") and "wait_for_viewers" not in sim("--wait-subscribers", "1")


# ---- live and from a bag, over the protocol ---------------------------------------------------------------------------
@pytest.mark.slow
def test_launch_serves_the_scene_live_to_a_foxglove_client(tmp_path):
    from visualization_msgs.msg import MarkerArray
    domain, port = fresh_domain(), free_port()
    got, out, code = watch([sys.executable, "-m", "swarm_bringup.launch", "--domain-id", domain, "--shape", "circle",
                            "-n", "3", "--duration", "8", "--no-record", "--quiet", "--foxglove", str(port),
                            "--wait-subscribers", "1"], ["/swarm/markers", "/tf"], env=env_for(domain))
    arr = decode(MarkerArray, got["/swarm/markers"])
    names = sorted(m.text for m in arr.markers if m.ns == "names")
    assert names == ["fb0", "fb1", "fb2"]
    assert {m.header.frame_id for m in arr.markers} == {"world"}
    assert code in (0, 1), out                       # the run ended normally (1: not viable after 8 s)
    assert "tick 0 waits for the viewer" in out and "summary (live, not recorded): t 8.0 s" in out


@pytest.fixture(scope="module")
def small_bag(tmp_path_factory):
    domain = fresh_domain()
    bag = tmp_path_factory.mktemp("fox") / "run.mcap"
    r = subprocess.run([sys.executable, "-m", "swarm_bringup.launch", "--domain-id", domain, "--shape", "square",
                        "-n", "3", "--duration", "5", "--record", str(bag), "--quiet"], env=env_for(domain),
                       capture_output=True, text=True, timeout=240)
    assert r.returncode in (0, 1) and bag.exists(), r.stdout + r.stderr      # 1: not viable after 5 s
    return bag


@pytest.mark.slow
def test_replay_serves_a_bag_to_a_foxglove_client(small_bag):
    from tf2_msgs.msg import TFMessage
    from visualization_msgs.msg import MarkerArray
    got, out, code = watch([sys.executable, "-m", "swarm_view.replay", str(small_bag), "--foxglove",
                            str(free_port()), "--wait", "60", "--rate", "5"], ["/tf", "/swarm/markers"],
                           end_timeout=60)
    frames = {t.child_frame_id for t in decode(TFMessage, got["/tf"]).transforms}
    assert frames == {"fb0/base_link", "fb1/base_link", "fb2/base_link", "payload"}
    arr = decode(MarkerArray, got["/swarm/markers"])
    assert sorted(m.text for m in arr.markers if m.ns == "names") == ["fb0", "fb1", "fb2"]
    assert code == 0, out
    assert "played" in out


def test_a_busy_port_is_a_clear_error(small_bag):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        r = subprocess.run([sys.executable, "-m", "swarm_view.replay", str(small_bag), "--foxglove", str(port)],
                           capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and f"--foxglove {port}: cannot serve on that port" in r.stderr
    assert "Traceback" not in r.stderr


def test_the_layout_file_is_the_one_the_code_writes():
    from pathlib import Path

    from swarm_view import foxglove_view
    path = Path(__file__).parents[1] / "docs" / "foxglove-layout.json"
    assert path.read_text() == foxglove_view.layout()
    text = path.read_text()
    assert "/swarm/markers" in text and "/swarm/state.com_error" in text and "/swarm/status" in text
    assert "/swarm/state.live_com_error" in text                     # the paper's metric beside ours
