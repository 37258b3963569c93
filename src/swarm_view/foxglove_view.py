"""The run in the Foxglove app over Foxglove's WebSocket protocol (the official foxglove-sdk); pure: no rclpy.

Foxglove (app or browser) -> "Open connection" -> "Foxglove WebSocket" -> ``ws://localhost:8765``. The channels are the
ROS topics a viewer needs (:data:`VIEW_TOPICS`: the scene, the transforms, ground truth, the agents' status, the
events, the payload and every robot's proximity scan), each with its ROS 2 schema (``ros2msg``) and its messages as
they are on the wire (CDR), so Foxglove decodes them exactly as it decodes a bag.

* live (``swarm-launch --foxglove [PORT]``): the ROS node of :mod:`swarm_view.foxglove_bridge` forwards the
  topics through the server and channels made here.
* bag (``swarm-replay BAG --foxglove [PORT]``): :func:`serve_bag` reads the bag with the mcap library (no ROS) and
  plays it once a viewer subscribes, at the run's pace times ``rate``, with the recorded log times.
* :func:`layout`: the layout file users import.
"""
from __future__ import annotations

import re
import threading
import time

from swarm_core.run import robot_name

DEFAULT_PORT = 8765
VIEW_TOPICS = re.compile(r"^(/swarm/(markers|state|status|events)|/tf|/tf_static|/payload/(polygon|com)"
                         r"|/[^/]+/proximity)$")
LATCHED_TOPICS = {"/tf_static", "/payload/polygon", "/payload/com"}
BRIDGE_NODE = "foxglove_view"          # the live bridge's node name (the simulator can wait for it)


def selected(topic: str) -> bool:
    return bool(VIEW_TOPICS.match(topic))


class _Viewers:
    """A foxglove ServerListener that counts channel subscriptions and wakes whoever waits for the first one."""

    def __init__(self):
        self.first = threading.Event()
        self.subscriptions = 0

    def on_subscribe(self, client, channel):
        self.subscriptions += 1
        self.first.set()

    def on_unsubscribe(self, client, channel):
        self.subscriptions = max(0, self.subscriptions - 1)


def check_port(port: int, option: str = "--foxglove") -> None:
    """The port can be served on localhost: a one-line error naming it now, not a traceback from the SDK later."""
    import socket

    from swarm_core.usage import UsageError
    if not 0 <= port <= 65535:
        raise UsageError(f"{option} {port}: not a port number (0-65535)")
    if port == 0:
        return
    with socket.socket() as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind(("127.0.0.1", port))
        except OSError as exc:
            raise UsageError(f"{option} {port}: cannot serve on that port ({exc.strerror}); pass another "
                             "port") from None


def start_server(port: int, name: str):
    """The SDK's WebSocket server on localhost:``port`` (0: any free port) and its viewer counter."""
    import foxglove
    viewers = _Viewers()
    server = foxglove.start_server(name=name, host="127.0.0.1", port=port, server_listener=viewers)
    return server, viewers


def channel(topic: str, schema_name: str, schema_text: bytes):
    import foxglove
    return foxglove.Channel(topic, message_encoding="cdr",
                            schema=foxglove.Schema(name=schema_name, encoding="ros2msg", data=schema_text))


# ---- a bag ----------------------------------------------------------------------------------------------------------
def serve_bag(path, port: int = DEFAULT_PORT, rate: float = 1.0, wait: float | None = None, echo=print) -> int:
    """Serve the bag's view topics to Foxglove: wait for a viewer (at most ``wait`` s; None = until stopped), then
    play the messages at ``rate`` times the recorded pace (0: as fast as possible). -> messages sent."""
    from mcap.reader import make_reader
    server, viewers = start_server(port, f"swarm-replay {path}")
    try:
        with open(path, "rb") as f:
            reader = make_reader(f)
            summary = reader.get_summary()
            channels = {}
            for cid, ch in summary.channels.items():
                if selected(ch.topic):
                    sch = summary.schemas[ch.schema_id]
                    channels[cid] = channel(ch.topic, sch.name, sch.data)
            echo(f"Foxglove: open ws://127.0.0.1:{server.port} in the Foxglove app ({len(channels)} channels); "
                 "playing once a viewer subscribes (Ctrl-C stops)")
            if not viewers.first.wait(timeout=wait):
                echo(f"no viewer subscribed within {wait:g} s")
                return 0
            sent, t0, w0 = 0, None, time.monotonic()
            for _, ch, msg in reader.iter_messages(topics=[c.topic for c in summary.channels.values()
                                                           if selected(c.topic)], log_time_order=True):
                t0 = msg.log_time if t0 is None else t0
                if rate > 0:
                    ahead = (msg.log_time - t0) * 1e-9 / rate - (time.monotonic() - w0)
                    if ahead > 0:
                        time.sleep(ahead)
                channels[ch.id].log(msg.data, log_time=msg.log_time)
                sent += 1
            time.sleep(0.5)                   # let the last messages leave before the server stops
            echo(f"played {sent} messages")
            return sent
    finally:
        server.stop()


# ---- the layout users import ------------------------------------------------------------------------------------------
LAYOUT_ROBOTS = 10       # the layout's plots list this many load shares and scans (the launcher's default swarm)


def layout(robots: int = LAYOUT_ROBOTS) -> str:
    """The Foxglove layout of ``docs/foxglove-layout.json`` (the SDK's layout API; a test keeps the file in sync):
    the 3D scene from above in ``world`` with the markers and the proximity scans, the CoM error and the load shares
    over time (and, in a tab, each robot's force on the payload during a transport: ``/swarm/forces``), and the
    agents' state table."""
    import json

    from foxglove import layouts as L
    scans = {f"/fb{i}/proximity": L.BaseRendererLaserScanTopicSettings(visible=True, point_size=4,
                                                                          color_mode="flat", flat_color="#2060c080")
             for i in range(robots)}
    scene = L.ThreeDeePanel(title="swarm (world, from above)", config=L.ThreeDeeConfig(
        follow_tf="world", follow_mode="follow-none",
        camera_state=L.ThreeDeeCameraState(distance=3.5, perspective=False, phi=0.0, target=(0.0, 0.0, 0.0),
                                           theta_offset=0.0),
        topics={"/swarm/markers": L.BaseRendererRosMarkerTopicSettings(visible=True),
                "/payload/polygon": L.BaseRendererRosPolygonTopicSettings(visible=False), **scans}))
    err = L.PlotPanel(title="CoM error [m] (1 cm, 3 cm)", config=L.PlotConfig(
        paths=[L.PlotSeries(value="/swarm/state.com_error", label="CoM error (robots carrying)", enabled=True,
                            timestamp_method="headerStamp"),
               L.PlotSeries(value="/swarm/state.live_com_error", label="paper's metric (every live robot)",
                            enabled=True, timestamp_method="headerStamp")],
        min_y_value=0.0, show_legend=True, y_axis_label="m"))
    shares = L.PlotPanel(title="load shares", config=L.PlotConfig(
        paths=[L.PlotSeries(value=f"/swarm/state.load_shares[{i}]", label=robot_name(i), enabled=True,
                            timestamp_method="headerStamp") for i in range(robots)],
        show_legend=True, legend_display="left"))
    forces = L.PlotPanel(title="force on the payload [N] (transport)", config=L.PlotConfig(
        paths=[L.PlotSeries(value=f"/swarm/forces.force[{i}]", label=robot_name(i), enabled=True,
                            timestamp_method="headerStamp") for i in range(robots)],
        min_y_value=0.0, show_legend=True, legend_display="left", y_axis_label="N"))
    states = L.TablePanel(title="agents (/swarm/status)", config=L.TableConfig(topic_path="/swarm/status"))
    transitions = L.StateTransitionsPanel(title="agent states", config=L.StateTransitionsConfig(paths=[
        L.StateTransitionsSeries(value=f'/swarm/status{{robot=="{robot_name(i)}"}}.state_name', label=robot_name(i),
                                 timestamp_method="headerStamp") for i in range(robots)]))
    right = L.SplitContainer(direction="column", items=[
        L.SplitItem(proportion=1, content=err),
        L.SplitItem(proportion=1, content=L.TabContainer(tabs=[L.TabItem(title="load shares", content=shares),
                                                              L.TabItem(title="forces", content=forces)])),
        L.SplitItem(proportion=1, content=L.TabContainer(tabs=[L.TabItem(title="states", content=transitions),
                                                              L.TabItem(title="status table", content=states)]))])
    top = L.Layout(content=L.SplitContainer(direction="row", items=[L.SplitItem(proportion=1.4, content=scene),
                                                                    L.SplitItem(proportion=1, content=right)]))
    return json.dumps(json.loads(top.to_json()), indent=2) + "\n"
