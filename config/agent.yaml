# Parameters of every agent node (swarm_agent), for all robots at once ("/**").
# Use: swarm-launch --params config/agent.yaml. Defaults shown; see docs/controller.md for why.
/**:
  ros__parameters:
    loops: 2                  # N wall-follow excursions before DONE
    refine: false             # beyond the paper: refine the support centroid after the loops
    a: 1.0                    # Eq. 1 robot-robot repulsion
    b: 0.1                    # Eq. 1 payload-beacon repulsion
    disperse_time: 10.0       # t_d [s]
    wall_follow_time: 3.0     # t_f [s]
    step_time: 2.0            # [s]
    outer_speed_cm_s: 3.0     # Eq. 2 v_o (ARGoS cm/s)
    turning_coefficient: 15.0 # Eq. 2 c_t
    offset: 0.7               # Eq. 2 o
    approach_speed: 0.1       # [m/s]
    disperse_max_speed: 0.1   # [m/s]
    peer_timeout: 2.0         # [s] a robot not heard for this long is no longer waited for
    ready_timeout: 30.0       # [s] longest wait in READY
    status_period: 1.0        # [s] heartbeat period on /swarm/status
