"""Agents on another host than the simulator: two network namespaces joined by a veth pair (scripts/two_hosts.sh),
DDS with SUBNET discovery across the link. The run must be the one a single host gives."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from helpers import env_for, fresh_domain, wait_until

pytestmark = pytest.mark.slow
SCRIPT = Path(__file__).resolve().parent.parent / "scripts" / "two_hosts.sh"
RUN = ["-n", "3", "--shape", "square", "--duration", "15", "--seed", "3", "--quiet"]


def _namespaces_allowed() -> bool:
    if not all(shutil.which(t) for t in ("unshare", "nsenter", "ip")):
        return False
    return subprocess.run(["unshare", "--user", "--map-root-user", "--net", "true"], capture_output=True).returncode == 0


def _net_namespaces(domain: str) -> dict:
    """{'sim' | 'agent': set of network namespaces} of this domain's simulator and agent processes."""
    out = {"sim": set(), "agent": set()}
    for p in Path("/proc").iterdir():
        try:
            env = (p / "environ").read_bytes().split(b"\0")
            cmd = (p / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            ns = os.readlink(p / "ns" / "net")
        except OSError:
            continue
        if f"ROS_DOMAIN_ID={domain}".encode() in env:
            for role, module in (("sim", "swarm_sim.node"), ("agent", "swarm_agent.node")):
                if module in cmd:
                    out[role].add(ns)
    return out


def _states(bag) -> list:
    from swarm_bags.bag import iter_messages
    return [(m.tick, [(p.x, p.y, p.theta) for p in m.poses], list(m.contact))
            for _, _, _, _, m in iter_messages(bag, {"/swarm/state"})]


@pytest.mark.skipif(not _namespaces_allowed(), reason="unprivileged user and network namespaces are not available")
def test_agents_in_another_network_namespace_give_the_same_run(tmp_path):
    domain = fresh_domain()
    env = dict(env_for(domain), PYTHON=sys.executable)
    two = subprocess.Popen([str(SCRIPT), *RUN, "--domain-id", domain, "--record", str(tmp_path / "two.mcap")],
                           env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    seen = {"sim": set(), "agent": set()}

    def both_seen() -> bool:          # (the process table: no event announces it)
        for k, v in _net_namespaces(domain).items():
            seen[k] |= v
        return two.poll() is not None or bool(seen["sim"] and seen["agent"])
    wait_until(both_seen, timeout=120, step=0.2)
    out, _ = two.communicate(timeout=300)
    assert two.returncode in (0, 1), out
    assert seen["sim"] and seen["agent"] and not seen["sim"] & seen["agent"], (seen, out)   # two 'hosts'
    domain = fresh_domain()
    one = subprocess.run([sys.executable, "-m", "swarm_bringup.launch", *RUN, "--domain-id", domain,
                          "--record", str(tmp_path / "one.mcap")], env=env_for(domain), capture_output=True,
                         text=True, timeout=300)
    assert one.returncode in (0, 1), one.stdout + one.stderr
    a, b = _states(tmp_path / "two.mcap"), _states(tmp_path / "one.mcap")
    assert len(a) == 151 and a == b
