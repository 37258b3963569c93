# Something that happened to a robot during a run (topic /swarm/events, published by the simulator, recorded).

std_msgs/Header header   # stamp: sim time of the tick it happened in [s]; frame_id: "world"
uint64 tick              # that tick
string robot             # the robot it happened to, e.g. "fb3"
string kind              # stop | remove | sensor | join (scheduled faults) | agent_failure (its agent went silent or crashed) | payload_moved (robot "payload": it moved while nothing should move it) | transport_too_weak (robot "payload", tick 0 of a transport run: the swarm's motors together cannot beat its ground friction)
string detail            # for people: what exactly (the sensor and mode, the join pose, the failure's reason)
