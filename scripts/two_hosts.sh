#!/usr/bin/env bash
# Two "hosts" on one machine, for trying (and testing) a run across machines: the launcher, simulator, planner and
# recorder in one network namespace (host A, 10.77.0.1), the agents in another (host B, 10.77.0.2, with its own
# /dev/shm so that no shared memory crosses), joined by a veth pair, over DDS with SUBNET discovery (multicast on the
# link, as on a real LAN). Needs unprivileged user namespaces (no root); iproute2 and util-linux.
#
# Usage: scripts/two_hosts.sh [swarm-launch arguments...]     (PYTHON: the interpreter with the project installed)
# On real machines there is nothing to set up: see the README, "Across machines".
set -euo pipefail
if [ -z "${SWARM_TWO_HOSTS_INNER:-}" ]; then
    exec env SWARM_TWO_HOSTS_INNER=1 unshare --user --map-root-user --net -- "$0" "$@"
fi
# host A: this user and network namespace
ip link set lo up
pidfile=$(mktemp)
unshare --net --mount -- sh -c 'mount -t tmpfs tmpfs /dev/shm && ip link set lo up && echo $$ > "$0" && exec sleep 100000' \
    "$pidfile" &
holder=$!
trap 'kill $holder 2>/dev/null || true; rm -f "$pidfile"' EXIT
for _ in $(seq 100); do [ -s "$pidfile" ] && break; sleep 0.1; done
B=$(cat "$pidfile")
[ -n "$B" ] || { echo "error: host B's namespace did not start" >&2; exit 1; }
ip link add swarm-a type veth peer name swarm-b
ip link set swarm-b netns "$B"
ip addr add 10.77.0.1/24 dev swarm-a
ip link set swarm-a up
ip route add 224.0.0.0/4 dev swarm-a
nsenter -t "$B" -n ip addr add 10.77.0.2/24 dev swarm-b
nsenter -t "$B" -n ip link set swarm-b up
nsenter -t "$B" -n ip route add 224.0.0.0/4 dev swarm-b
echo "host A 10.77.0.1: launcher, simulator, planner, recorder; host B 10.77.0.2 (pid $B): the agents"
"${PYTHON:-python3}" -m swarm_bringup.launch --discovery SUBNET --agent-prefix "nsenter -t $B -n -m" "$@"
