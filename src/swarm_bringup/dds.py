"""DDS settings of a run (pure: no rclpy): past 32 participants on one host, and a lockstep tick of more bytes than
Fast DDS's shared-memory segment holds.

rmw_fastrtps' localhost discovery (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``) announces a new participant to the
ports of the first 32 participants of the host only (its initial-peers range), so in a graph of more processes the
later ones are never found (measured: 45 processes, the 13 last saw 33 nodes of 45). For such a run the launcher
writes a Fast DDS profile that keeps all traffic on the loopback interface (UDP on 127.0.0.1 only) and announces to
as many participant ports as the run has processes, and gives it to every node
(``FASTRTPS_DEFAULT_PROFILES_FILE``; with it the discovery range is SUBNET, so that rmw_fastrtps applies the profile
as it is: the profile, not the range, keeps the traffic on this host). A profile the user set is left alone.

The profile leaves Fast DDS's shared-memory transport out: with 50 processes per run, a start-up hung for good
twice in a Fast DDS shared-memory port lock (``SharedMemManager::Port::regenerate_port``, seen with gdb) left
behind by the killed processes of an earlier run; loopback UDP has no such state.

A big swarm's tick is more bytes than the shared-memory transport's default segment (512 kB per participant): at 200
robots the range-and-bearing readings alone are about 1 MB a tick (200 x ~117 readings). The bundles then did not fit,
went out late through repairs, and the lockstep waits ran out (14 stalls in a 100-tick run; the bare messaging floor
10 ticks/s). For such a run (and no more than 32 participants) the launcher writes a profile with a shared-memory
segment four times the tick's bytes (:func:`shm_segment`, at most 32 MB; the pages are used as the bytes flow, in
``/dev/shm``) beside loopback UDP: measured on 2 cores at 200 robots, 0 stalls and 7.5 ticks/s against 14 and 4.9,
the floor 110-124 ticks/s against 10-11. Smaller runs keep Fast DDS's defaults (no gain measured at 50 and 100).

Participant ports are 7400 + 250 * domain + 10 + 2 * id: more than about 115 processes on one domain use the next
domain's ports, so two such runs should not use adjacent ROS_DOMAIN_IDs.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

LOCALHOST_PEERS = 32          # participants rmw_fastrtps' localhost discovery reaches
SPARE = 16                    # peers announced to beyond the run's own (tools: ros2 topic echo, a viewer)
SHM_DEFAULT = 512 * 1024      # Fast DDS's shared-memory segment per participant when no profile sets it [bytes]
SHM_MAX = 32 * 1024 * 1024    # the largest segment a run asks for [bytes]
READING_BYTES = 48            # one range-and-bearing reading on the wire, about (sender, range, bearing, data) [bytes]

PROFILE = """<?xml version="1.0" encoding="UTF-8" ?>
<!-- written by swarm-launch: {what} (swarm_bringup/dds.py) -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>{shm_descriptor}
      <transport_descriptor>
        <transport_id>swarm_loopback</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>{peers}</maxInitialPeersRange>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="swarm_localhost" is_default_profile="true">
      <rtps>
        <userTransports>{shm_transport}
          <transport_id>swarm_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
"""
SHM_DESCRIPTOR = """
      <transport_descriptor>
        <transport_id>swarm_shm</transport_id>
        <type>SHM</type>
        <segment_size>{segment}</segment_size>
      </transport_descriptor>"""
SHM_TRANSPORT = """
          <transport_id>swarm_shm</transport_id>"""


def shm_segment(robots: int) -> int | None:
    """The shared-memory segment a lockstep run of ``robots`` asks for [bytes]: None while every reading of a tick
    (at most robots x robots) fits Fast DDS's default segment; else four ticks' bytes, a power of two, at most
    SHM_MAX."""
    tick = robots * robots * READING_BYTES
    if tick <= SHM_DEFAULT:
        return None
    return min(SHM_MAX, 1 << math.ceil(math.log2(4 * tick)))


def plan(participants: int, robots: int) -> tuple[str, int | None] | None:
    """Whether a run of ``participants`` and ``robots`` (bundled lockstep robots; 0 for any other run) needs a
    profile of its own: (why, in a line; its shared-memory segment [bytes] or None), or None when Fast DDS's
    defaults do. Past 32 participants the loopback profile, without shared memory; else, for a big swarm's ticks,
    the shared-memory one."""
    if participants > LOCALHOST_PEERS:
        return (f"{participants} DDS participants on this host: localhost discovery (rmw_fastrtps' own reaches "
                f"{LOCALHOST_PEERS})", None)
    segment = shm_segment(robots)
    if segment is None:
        return None
    return f"{robots} robots' ticks: a {segment // 2**20} MB shared-memory segment and localhost discovery", segment


def environment(participants: int, discovery: str, folder: Path, environ=None, robots: int = 0) -> dict:
    """The environment variables for every process of a run of ``participants`` DDS participants (processes) and
    ``robots`` robots: nothing with SUBNET discovery, when the user set a profile, or when :func:`plan` needs none;
    else that profile, written to ``folder``."""
    environ = os.environ if environ is None else environ
    chosen = plan(participants, robots)
    if discovery != "LOCALHOST" or "FASTRTPS_DEFAULT_PROFILES_FILE" in environ \
            or "FASTDDS_DEFAULT_PROFILES_FILE" in environ or chosen is None:
        return {}
    what, segment = chosen
    text = PROFILE.format(what=what, peers=participants + SPARE,
                          shm_descriptor="" if segment is None else SHM_DESCRIPTOR.format(segment=segment),
                          shm_transport="" if segment is None else SHM_TRANSPORT)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "fastdds_localhost.xml"
    path.write_text(text)
    return {"FASTRTPS_DEFAULT_PROFILES_FILE": str(path), "ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}
