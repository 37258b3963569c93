# The bytes a robot asks its range-and-bearing actuator to broadcast (topic /<robot>/rab_data).
std_msgs/Header header   # stamp: sim time of the tick this answers (lockstep) [s]
uint8[] data             # opaque payload, at most 64 bytes (larger is truncated by the simulator)
