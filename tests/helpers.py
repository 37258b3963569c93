"""Helpers for tests that run real processes over DDS."""
import itertools
import os
import subprocess
import threading
import time

_next = itertools.count(1)


def fresh_domain() -> str:
    """A ROS_DOMAIN_ID for one test's own graph, distinct from the session's and from other tests of this run."""
    base = int(os.environ["ROS_DOMAIN_ID"])
    return str((base + next(_next)) % 100 + 1)


NO_DDS_DOMAIN = "240"          # beyond Fast DDS's ports: no participant can be created (make test-fast)


def env_for(domain: str | None = None) -> dict:
    env = dict(os.environ)
    if domain is not None:
        env["ROS_DOMAIN_ID"] = domain
    if os.environ.get("SWARM_TEST_NO_DDS") == "1":
        env["ROS_DOMAIN_ID"] = NO_DDS_DOMAIN
    return env


def stop(proc: subprocess.Popen, timeout=10.0) -> str:
    """SIGINT, then SIGKILL if needed; return what the process printed."""
    if proc.poll() is None:
        proc.send_signal(2)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    return proc.stdout.read() if proc.stdout else ""




def wait_until(condition, timeout: float, step: float = 0.05) -> bool:
    """Wait (at most ``timeout`` s) until ``condition()`` holds, for conditions no event announces (the process
    table, a publisher's match count): the tests' one polling loop."""
    end = time.monotonic() + timeout
    while not condition():
        if time.monotonic() >= end:
            return False
        time.sleep(step)
    return True


class Listener:
    """One topic's messages heard in this process, on an rclpy context of its own on ``domain`` (what a viewer or
    a user's node would be); ``wait_for`` is woken by each message."""

    def __init__(self, domain: str, msg_type, topic: str, qos=10, name: str = "test_listener"):
        import rclpy
        self.ctx = rclpy.Context()
        self.ctx.init(domain_id=int(domain))
        self.node = rclpy.create_node(name, context=self.ctx)
        self.msgs, self.wall = [], []
        self.arrived = threading.Condition()
        self.node.create_subscription(msg_type, topic, self._on, qos)
        self.ex = rclpy.executors.SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self.alive = True
        self.th = threading.Thread(target=self._spin, daemon=True)
        self.th.start()

    def _on(self, m):
        with self.arrived:
            self.msgs.append(m)
            self.wall.append(time.monotonic())
            self.arrived.notify_all()

    def _spin(self):
        while self.alive and self.ctx.ok():
            self.ex.spin_once(timeout_sec=0.05)

    def wait_for(self, condition, timeout: float) -> bool:
        """Wait (at most ``timeout`` s) until ``condition(messages)`` holds."""
        with self.arrived:
            return self.arrived.wait_for(lambda: condition(self.msgs), timeout=timeout)

    def close(self):
        self.alive = False
        self.th.join(5)
        self.ex.shutdown()
        self.node.destroy_node()
        self.ctx.try_shutdown()
