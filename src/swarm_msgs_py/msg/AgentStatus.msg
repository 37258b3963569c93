# Heartbeat and "ready" broadcast of one agent (topic /swarm/status).

# controller states (state field)
uint8 ALIGN=0         # turning to face the payload beacon
uint8 APPROACH=1      # driving towards the payload until the proximity ring reports contact
uint8 READY=2         # in contact, waiting until every live agent is ready
uint8 DISPERSE=3      # sliding along the payload, driven by the inverse-square repulsion (Eq. 1)
uint8 WALL_FOLLOW=4   # following the payload boundary (Eq. 2)
uint8 STEP=5          # one more step along the repulsion force before the next cycle
uint8 REFINE=6        # optional decentralized refinement of the support centroid (beyond the paper)
uint8 DONE=7          # loop finished: stopped in contact
uint8 GOTO_SLOT=8     # planned methods: driving to the assigned grasp point
uint8 HOLD=9          # planned methods: holding the assigned grasp point
uint8 FAILED=10       # the controller raised an error and stopped the robot
uint8 TRANSPORT=11    # collective transport: gripping the payload and driving it towards the goal beacon
uint8 ARRIVED=12      # collective transport: the payload's CoM has reached the goal; holding it there

std_msgs/Header header     # stamp: sim time of the last tick the agent answered [s]
string robot               # robot name, e.g. "fb0"
uint8 state                # one of the constants above
string state_name          # the same state as text, for people and tools
bool ready                 # true once the agent has reached the payload in the current cycle
uint32 cycle               # number of completed approach-disperse-wall-follow loops
bool contact               # the proximity ring reports contact with something
float64 com_error_estimate # the agent's own estimate of the support-centroid error from its RAB readings [m]; NaN if unknown
