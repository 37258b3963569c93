# One range-and-bearing reading: what a receiving robot perceives of one emitter during one tick.
# Emitters are the other robots within range and the payload's CoM beacon (sender == PAYLOAD_BEACON).

# sender name used by the beacon placed at the payload's centre of mass
string PAYLOAD_BEACON="payload"

string sender      # name of the emitter (robot name such as "fb3", or PAYLOAD_BEACON)
float64 range      # distance from the receiver's centre to the emitter's centre [m]
float64 bearing    # direction of the emitter in the receiver's base_link frame, REP-103 (x forward, CCW positive) [rad], in [-pi, pi]
uint8[] data       # the bytes the emitter broadcasts this tick (empty for the beacon); see swarm_agent/protocol.py
