# Ground truth and metrics of the whole swarm for one tick (topic /swarm/state). Agents never subscribe to it.
std_msgs/Header header              # stamp: sim time [s]; frame_id: "world"
uint64 tick                         # tick index (0 = initial state)
string[] robots                     # robot names, in a fixed order used by every array below
geometry_msgs/Pose2D[] poses        # robot poses in the world frame (x, y [m], theta [rad])
bool[] contact                      # robot carries: touches the payload, on the field and not stopped
bool[] failed                       # the robot is stopped: a stop or remove fault, or its agent went silent or crashed
uint8 ACTIVE=0                      # status: on the field and driven by its agent
uint8 FAILED=1                      # status: stopped where it is (a stop fault, or its agent died); carries nothing
uint8 REMOVED=2                     # status: taken off the field
uint8 ABSENT=3                      # status: not on the field yet (it joins later)
uint8 MALICIOUS=4                   # status: its agent attacks (swarm-launch --malicious); push/drag ones never count as carriers
uint8[] status                      # per robot (same order): one of the constants above
geometry_msgs/Pose2D payload_pose   # payload frame origin in the world frame
geometry_msgs/Point com             # payload centre of mass in the world frame [m]
float64 com_error                   # distance from the CoM to the support centroid of the robots in contact [m]; NaN if none touches
bool viable                         # the CoM lies inside the convex hull of the robots in contact
float64 stability_margin            # signed distance from the CoM to that hull's boundary (positive inside) [m]; NaN if undefined
float64[] load_shares               # per robot (same order): fraction of the payload weight it carries (0 if not in contact)
float64 live_com_error              # the paper's metric: CoM error over every live robot (status ACTIVE: on the field, not stopped, not malicious; touching or not) [m]: equals com_error when every live robot carries (and no malicious one does); NaN if none is live
bool live_viable                    # the CoM lies inside the convex hull of every live robot's position (the paper's viability)
float64 payload_drift               # how far the payload's CoM moved since tick 0 [m]; before transport nothing should move it
