# Everything one robot's controller sets for one tick, in one message (topic /<robot>/actuation), the way an ARGoS
# controller sets all its actuators once per step. In lockstep the simulator steps once every live robot has sent
# the Actuation stamped with the current tick; a robot driven by a foreign controller uses geometry_msgs/TwistStamped
# on /<robot>/cmd_vel instead (see the README's topic table).
std_msgs/Header header       # stamp: sim time of the tick this answers [s]; frame_id: "<robot>/base_link"
geometry_msgs/Twist twist    # differential drive: linear.x forward speed [m/s], angular.z turn rate [rad/s]
uint8[] rab_data             # the bytes its range-and-bearing actuator broadcasts, at most 64 (larger is truncated);
                             # they reach the others' readings of the next tick
bool gripper                 # close the gripper (it holds the payload once within reach); false = open
