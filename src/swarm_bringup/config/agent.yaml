# Parameters of every agent node (swarm_agent), for all robots at once ("/**").
# Use: swarm-launch --params agent (this installed file) or --params PATH. Defaults shown; see docs/controller.md for why.
/**:
  ros__parameters:
    loops: 2                  # N wall-follow excursions before DONE
    refine: false             # beyond the paper: refine the support centroid after the loops
    a: 1.0                    # Eq. 1 robot-robot repulsion
    b: 0.0                    # Eq. 1 payload-beacon repulsion (0 by default: docs/controller.md)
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
    contact_threshold: 0.5    # proximity reading that counts as touching the payload (2 cm)
    contact_release: 0.25     # touching ends below this reading (about 4 cm)
    # refinement (beyond the paper; on for potential-refine and hybrid)
    refine_max_speed: 0.03    # [m/s]
    refine_deadband: 0.0015   # [m]
    explore_error: 0.005      # [m] a stuck swarm above this estimated error explores out of its local minimum
    explore_after: 5.0        # [s] without 1 mm of progress before exploring
    explore_time: 12.0        # [s] longest exploration along the payload
    raw_io: true              # proximity, rab, cmd_vel, rab_data as serialized CDR (swarm_core/cdr.py)
