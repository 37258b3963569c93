"""DDS settings of a run (pure: no rclpy): past 32 participants on one host.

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

Participant ports are 7400 + 250 * domain + 10 + 2 * id: more than about 115 processes on one domain use the next
domain's ports, so two such runs should not use adjacent ROS_DOMAIN_IDs.
"""
from __future__ import annotations

import os
from pathlib import Path

LOCALHOST_PEERS = 32          # participants rmw_fastrtps' localhost discovery reaches
SPARE = 16                    # peers announced to beyond the run's own (tools: ros2 topic echo, a viewer)

PROFILE = """<?xml version="1.0" encoding="UTF-8" ?>
<!-- written by swarm-launch: localhost-only discovery for {participants} participants (swarm_bringup/dds.py) -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarm_loopback</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>{peers}</maxInitialPeersRange>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="swarm_localhost" is_default_profile="true">
      <rtps>
        <userTransports>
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


def environment(participants: int, discovery: str, folder: Path, environ=None) -> dict:
    """The environment variables for every process of a run of ``participants`` DDS participants (processes):
    nothing within Fast DDS's localhost reach, with SUBNET discovery, or when the user set a profile; else the
    profile above, written to ``folder``."""
    environ = os.environ if environ is None else environ
    if discovery != "LOCALHOST" or participants <= LOCALHOST_PEERS or "FASTRTPS_DEFAULT_PROFILES_FILE" in environ \
            or "FASTDDS_DEFAULT_PROFILES_FILE" in environ:
        return {}
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "fastdds_localhost.xml"
    path.write_text(PROFILE.format(participants=participants, peers=participants + SPARE))
    return {"FASTRTPS_DEFAULT_PROFILES_FILE": str(path), "ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}
