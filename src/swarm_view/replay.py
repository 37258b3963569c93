"""``swarm-replay BAG``: play a recorded run back onto the graph, or summarise and plot it from the bag alone.

Default: republish every recorded topic (``/clock`` included) with its recorded timing, so other nodes, or a Foxglove
bridge, see the run again. ``--summary`` (``--json``), ``--plot OUT.png`` and ``--animate OUT.gif`` read the bag and
never touch DDS; nor does ``--foxglove [PORT]``, which serves the bag to the Foxglove app over its WebSocket protocol.
"""
from __future__ import annotations

import argparse
import json
import signal
import sys
import time

from swarm_bags.bag import BagError, format_summary, iter_messages, load_run, summary
from swarm_core.usage import UsageError, check_writable

from .foxglove_view import DEFAULT_PORT, check_port


def build_parser():
    ap = argparse.ArgumentParser(prog="swarm-replay", description=__doc__.split("\n\n")[0])
    ap.add_argument("bag")
    ap.add_argument("--rate", type=float, default=1.0, help="playback speed factor (2 = twice as fast)")
    ap.add_argument("--topics", nargs="+", help="only these topics")
    ap.add_argument("--loop", action="store_true", help="play again and again until Ctrl-C")
    ap.add_argument("--delay", type=float, default=1.0, help="wall seconds to wait before playing (discovery)")
    ap.add_argument("--summary", action="store_true", help="print the run's metrics from the bag")
    ap.add_argument("--json", action="store_true", help="with --summary: one JSON object")
    ap.add_argument("--plot", metavar="PNG", help="final configuration and CoM error over time")
    ap.add_argument("--animate", metavar="OUT.gif|OUT.mp4", help="an animation of the run (.mp4 needs ffmpeg)")
    ap.add_argument("--foxglove", type=int, nargs="?", const=DEFAULT_PORT, metavar="PORT",
                    help="serve the bag to the Foxglove app on ws://127.0.0.1:PORT (default port "
                         f"{DEFAULT_PORT}) instead of the ROS graph: plays at --rate once a viewer subscribes")
    ap.add_argument("--wait", type=float, default=None, metavar="S",
                    help="with --foxglove: give up when no viewer subscribed within S wall seconds (default: wait)")
    return ap


def validate(opts):
    if opts.json and not opts.summary:
        raise UsageError("--json goes with --summary (replaying a bag prints no JSON)")
    if opts.rate <= 0:
        raise UsageError(f"--rate must be positive, got {opts.rate}")
    if opts.foxglove is not None:
        if opts.summary or opts.plot or opts.animate or opts.loop or opts.topics:
            raise UsageError("--foxglove serves the bag as it is: not with --summary, --plot, --animate, --loop or "
                             "--topics")
        check_port(opts.foxglove)
    if opts.wait is not None and (opts.foxglove is None or opts.wait <= 0):
        raise UsageError("--wait goes with --foxglove and must be positive")
    if opts.plot:
        if not opts.plot.lower().endswith((".png", ".pdf", ".svg")):
            raise UsageError(f"--plot {opts.plot}: give a .png, .pdf or .svg file")
        check_writable(opts.plot, "--plot")
    if opts.animate:
        from .figures import animation_writer
        animation_writer(opts.animate)          # a clear error for an unknown format or a missing encoder
        check_writable(opts.animate, "--animate")


def _qos(meta: str):
    import yaml
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    latched, best_effort = False, False
    try:
        for q in yaml.safe_load(meta) or []:
            latched |= q.get("durability") == "transient_local"
            best_effort |= q.get("reliability") == "best_effort"
    except yaml.YAMLError:
        pass
    return QoSProfile(depth=100, history=HistoryPolicy.KEEP_LAST,
                      reliability=ReliabilityPolicy.BEST_EFFORT if best_effort else ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def _channels(path):
    from mcap.reader import make_reader
    with open(path, "rb") as f:
        s = make_reader(f).get_summary()
    if s is None:
        return {}
    return {c.topic: (s.schemas[c.schema_id].name, c.metadata.get("offered_qos_profiles", ""))
            for c in s.channels.values()}


def _flush(pubs, timeout: float = 2.0) -> None:
    """Wait (at most ``timeout`` s) until the readers have acknowledged what was published: a reliable sample still
    in flight is lost when the process exits."""
    from rclpy.duration import Duration
    end = time.monotonic() + timeout
    for pub in pubs:
        left = end - time.monotonic()
        if left <= 0 or not pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9))):
            print("warning: some readers did not acknowledge the last messages in time", file=sys.stderr)
            return


def play(path, rate: float, topics, loop: bool, delay: float) -> int:
    import rclpy

    from swarm_bags.recorder import import_type
    chans = _channels(path)
    stop = {"flag": False}
    rclpy.init()
    node = rclpy.create_node("swarm_replay")
    signal.signal(signal.SIGINT, lambda *_: stop.__setitem__("flag", True))
    signal.signal(signal.SIGTERM, lambda *_: stop.__setitem__("flag", True))
    pubs = {}
    try:
        for topic, (type_name, meta) in chans.items():
            if topics and topic not in topics:
                continue
            try:
                pubs[topic] = node.create_publisher(import_type(type_name), topic, _qos(meta))
            except (ImportError, AttributeError, ValueError) as exc:
                print(f"warning: cannot replay {topic} ({type_name}): {exc}", file=sys.stderr)
        if not pubs:
            print("error: nothing to replay (no matching topics)", file=sys.stderr)
            return 2
        time.sleep(max(0.0, delay))
        n = 0
        while not stop["flag"]:
            w0, t0 = time.monotonic(), None
            for topic, _, log_t, _, raw in iter_messages(path, topics=list(pubs), decode=False):
                if stop["flag"]:
                    break
                t0 = log_t if t0 is None else t0
                wait = w0 + (log_t - t0) * 1e-9 / rate - time.monotonic()
                if wait > 0:
                    time.sleep(wait)
                pubs[topic].publish(bytes(raw))
                n += 1
            if not loop:
                break
        _flush(pubs.values())
        print(f"replayed {n} messages on {len(pubs)} topics")
        return 130 if stop["flag"] else 0
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def main(argv=None) -> int:
    opts = build_parser().parse_args(argv)
    try:
        validate(opts)
    except (UsageError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        if opts.summary or opts.plot or opts.animate:
            if opts.summary:
                s = summary(opts.bag)
                print(json.dumps(s) if opts.json else format_summary(s))
            if opts.plot or opts.animate:
                from .figures import animate_run, plot_run
                d = load_run(opts.bag, keep_states=True)      # trajectories, frames
                if d.final is None:
                    raise BagError(f"{opts.bag}: no /swarm/state messages to plot")
                if opts.plot:
                    plot_run(d, opts.plot)
                    print(f"figure: {opts.plot}", file=sys.stderr if opts.json else sys.stdout)
                if opts.animate:
                    animate_run(d, opts.animate)
                    print(f"animation: {opts.animate}", file=sys.stderr if opts.json else sys.stdout)
            return 0
        if opts.foxglove is not None:
            from .foxglove_view import serve_bag
            summary(opts.bag)                             # a clear error for a file that is not a run's bag
            try:
                serve_bag(opts.bag, opts.foxglove, opts.rate, opts.wait)
            except KeyboardInterrupt:
                return 130
            return 0
        return play(opts.bag, opts.rate, opts.topics, opts.loop, opts.delay)
    except BagError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
