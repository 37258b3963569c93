# Ground truth and metrics of the whole swarm for one tick (topic /swarm/state). Agents never subscribe to it.
std_msgs/Header header              # stamp: sim time [s]; frame_id: "world"
uint64 tick                         # tick index (0 = initial state)
string[] robots                     # robot names, in a fixed order used by every array below
geometry_msgs/Pose2D[] poses        # robot poses in the world frame (x, y [m], theta [rad])
bool[] contact                      # robot touches the payload
bool[] failed                       # the robot's agent went silent or crashed; the robot is stopped
geometry_msgs/Pose2D payload_pose   # payload frame origin in the world frame
geometry_msgs/Point com             # payload centre of mass in the world frame [m]
float64 com_error                   # distance from the CoM to the support centroid of the robots in contact [m]; NaN if none touches
bool viable                         # the CoM lies inside the convex hull of the robots in contact
float64 stability_margin            # signed distance from the CoM to that hull's boundary (positive inside) [m]; NaN if undefined
float64[] load_shares               # per robot (same order): fraction of the payload weight it carries (0 if not in contact)
