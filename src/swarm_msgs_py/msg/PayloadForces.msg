# The force each robot applies to the payload in one tick (topic /swarm/forces, published in transport runs: a goal set).
# Measured from the physics: each robot's gripper-joint impulse and its contact impulses on the payload, per physics
# substep divided by the substep, averaged over the tick.
std_msgs/Header header      # stamp: sim time [s]; frame_id: "world"
string[] robots             # robot names, in the order of /swarm/state
float64[] force             # |force| of each robot on the payload over the last tick [N]
float64[] share             # each robot's force over the sum of them (0 for all when none applies any)
bool[] gripped              # its gripper holds the payload
geometry_msgs/Point goal    # the goal beacon's position in the world frame [m]
