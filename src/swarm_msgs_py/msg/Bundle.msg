# Several robots' messages of one tick in one message: the lockstep transport between the simulator and one agent
# process (topics /swarm/bundle/<group>/readings and /swarm/bundle/<group>/answers). Each packet is exactly the
# serialized message (CDR, with its encapsulation header) that would be published on its own per-robot topic.
std_msgs/Header header   # stamp: sim time of the tick [s]; frame_id: the group (agent process) it is for or from
string[] topics          # per packet: the per-robot topic it stands for, e.g. /fb3/proximity
string[] types           # per packet: that topic's message type, e.g. sensor_msgs/msg/LaserScan
uint32[] ends            # per packet: where its bytes end in data
uint8[] data             # the packets' serialized messages, back to back
