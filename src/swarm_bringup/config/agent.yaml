# Every parameter of the agent nodes (swarm_agent), for all robots at once, with its default.
# Use: swarm-launch --params agent (this installed file, edited) or --params PATH; see
# docs/controller.md for why each value. Written by 'make config' (swarm_bringup.parameters); a test keeps it in sync.
/**/agent:
  ros__parameters:
    # method: potential    # set by swarm-launch (its options, the method); the method this agent runs: potential, potential-refine, oddrugs, hybrid (it sets the defaults of the controller parameters; each one set explicitly overrides it)
    status_period: 1.0    # sim seconds between heartbeats on /swarm/status
    # tick_rate: 10.0    # set by swarm-launch (its options, the method); ticks per simulated second; must match the simulator's
    # plan: ''    # set by swarm-launch (its options, the method); planned methods with replan: the launch plan as JSON (payload vertices and CoM, the planner's algorithm and seed, every robot's slot), written by the launcher; '' = no re-planning
    raw_io: true    # sensor and actuator topics as serialized CDR (swarm_core.cdr), skipping rclpy's message conversion
    # num_robots: 0    # set by swarm-launch (its options, the method); robots to wait for in READY (0 = every robot heard)
    # ready_timeout: 30.0    # set by swarm-launch (its options, the method); [s] longest wait in READY (a robot that cannot reach the payload must not block)
    # make_room_speed: 0.05    # set by swarm-launch (its options, the method); [m/s] top speed of READY robots making room for peers not yet ready (0: they wait still; the step's default, as in the paper)
    # loops: 2    # set by swarm-launch (its options, the method); N: wall-follow excursions; the (N+1)-th dispersion ends in DONE (or REFINE)
    # refine: false    # set by swarm-launch (its options, the method); beyond the paper: decentralized refinement of the support centroid after the loops
    a: 1.0    # Eq. 1 robot-robot repulsion gain
    # b: 0.0    # set by swarm-launch (its options, the method); Eq. 1 payload-beacon repulsion gain; its default is the dispersion's (DISPERSIONS; docs/controller.md)
    # dispersion: slide    # set by swarm-launch (its options, the method); how a robot moves under Eq. 1: 'step' (the paper's reading: face F, take a bounded step, come back to the payload), 'slide' (F projected on the payload's tangent, sliding in contact) or 'continuous' (the slide from first contact to the end, no stops: the paper's future work)
    disperse_time: 10.0    # t_d [s] (paper: 10 s)
    disperse_max_speed: 0.1    # [m/s] speed = max * tanh(|F_t| / force_scale)
    force_scale: 1.0    # tangential force that gives 76 % of the top speed
    force_deadband: 0.05    # tangential force below which the robot stays put
    force_release: 0.5    # a moving robot stops below force_release * force_deadband (hysteresis)
    step_time: 2.0    # slide: the 'another step along the repulsion force' [s]
    adapt: false    # in DONE, re-disperse when the set of robots this one hears changed (one fell silent for peer_timeout, or a newcomer appeared); off by default: measured, it helps after a removal and hurts beside a stopped robot (docs/controller.md)
    approach_speed: 0.1    # [m/s] approach speed
    search_turn: 1.0    # [rad] heading error used to turn in place while no beacon is heard
    align_tolerance: 0.2    # [rad] ALIGN ends when the beacon is this close to the front
    avoid_range: 0.25    # [m] rim-to-rim distance below which a robot ahead pushes an approaching one aside
    avoid_weight: 2.0    # weight of the push aside at contact (falls off quadratically to avoid_range)
    avoid_push: 0.5    # share of the push that points away from the robot ahead (the rest goes round it)
    # detour: false    # set by swarm-launch (its options, the method); approach: head straight for the beacon (no avoidance at a distance: its push back held robots still behind a row); a robot whose way in a touching body (a robot, a ghost) blocks goes through a gap wide enough for it, else round the crowd's edge on the side with fewer robots heard, until the way in is free (docs/controller.md)
    detour_gap: 0.03    # [m] detour: a body this close (rim to rim) whose disc lies across the straight way in blocks it
    detour_keep: 0.01    # [m] detour: rim-to-rim gap kept to the body followed
    detour_hold: 0.0    # [s] detour: the side chosen round a crowd is kept until the way in has been free this long (a gap between a crowd's rows does not turn the robot back; 0: chosen again at each block; measured both ways in docs/controller.md)
    detour_reversals: 4    # detour: once the side round a crowd has been reversed this many times on the way in, it is kept until the robot reaches the payload (a robot that turns back at each end of a packed face goes on round it instead; 0: chosen again at each block, always)
    contact_threshold: 0.5    # proximity reading that counts as touching (0.5 = 2 cm from the rim)
    contact_release: 0.25    # touching ends below this reading (about 4 cm): hysteresis, so that a robot rounding a corner does not flicker in and out of the others' estimate
    robot_ray_margin: 0.15    # [rad] a proximity ray this close to a heard robot's disc sees that robot, not the payload
    robot_ray_reach: 0.03    # [m] beyond 2R + the proximity range, a heard robot masks no ray
    turn_gain: 2.0    # [rad/s per rad] heading controller gain
    turn_max_rate: 1.5    # [rad/s] top turn rate when turning in place
    drive_max_rate: 2.0    # [rad/s] top turn rate while driving
    slide_gap: 0.005    # [m] rim-to-payload gap kept while sliding (DISPERSE, STEP, REFINE, READY)
    slide_gap_gain: 20.0    # [rad/m] heading bend per metre of gap error
    slide_max_bend: 0.5    # [rad] largest heading bend towards or away from the payload
    slide_turn_first: 0.7    # [rad] sliding: a larger heading error turns in place first
    blocked_gap: 0.02    # [m] a robot closer than this (rim to rim) right ahead blocks the way
    blocked_angle: 1.0471975511965976    # [rad] half-width of 'right ahead' for blocked_gap
    outer_speed_cm_s: 3.0    # Eq. 2 v_o [cm/s] (paper: 3 cm/s)
    inner_base_cm_s: 1.0    # the '+1' of Eq. 2 [cm/s]
    turning_coefficient: 15.0    # Eq. 2 c_t [cm/s per unit of reading]
    offset: 0.7    # Eq. 2 o, desired highest reading (0.7 = 1.4 cm from the payload)
    wall_follow_time: 3.0    # t_f [s]
    step_length: 0.05    # step: the longest step [m] (the cap of step_gain * |F|)
    step_gain: 0.005    # step: step length per unit of |F| [m]
    step_speed: 0.1    # step: driving speed of a step [m/s]
    face_tolerance: 0.15    # step: a step starts once F is this close to the front [rad]
    step_timeout: 5.0    # step: the longest STEP state (turn, then the one step) [s]
    step_return: 0.5    # step: after a step, a robot whose highest proximity reading is below this goes back to the payload before the next one (0.5 = contact_threshold: after every step; 0: only once it no longer sees the payload)
    step_turn_rate: 4.286    # step: top turn rate when facing F [rad/s] (default: the wheels' limit, 2 x 0.30 m/s over the 0.14 m axle)
    step_turn_gain: 10.0    # step: turn rate per radian still to turn when facing F [1/s] (10: the rest of the turn in one 10 Hz tick, up to step_turn_rate)
    step_orient: false    # step: before Eq. 2's wall-follow, face along the payload the way F pushes, so the wall-follow goes that way (off: it goes the way the proximity sums say)
    peer_timeout: 2.0    # [s] a robot not heard for this long is no longer waited for
    # ghosts: false    # set by swarm-launch (its options, the method); remember where each peer was last heard (world frame, from the positioning sensor); a peer silent for peer_timeout whose body the proximity ring still sees there is a dead weight: its rays are not payload and it blocks the way; one no longer seen is forgotten (needs the positioning sensor; docs/controller.md)
    # relay: false    # set by swarm-launch (its options, the method); broadcast its own world position and relay where the robots it knows of are (a few per tick, with the age of that knowledge), and count the carriers it cannot hear in its centroid estimate (needs the positioning sensor; for payloads wider than the 3 m range-and-bearing)
    relay_age: 6.0    # [s] relayed knowledge older than this is not counted (a silent robot drops out)
    witness_range: 2.5    # [m] relay and replan: a robot is declared lost (and the declaration relayed) by a robot that has not heard it for peer_timeout although every place it can have reached since its freshest news (honest_speed times the news' age round where it was) lies within this distance: the range-and-bearing's 3 m less a margin for the readings' noise; silence alone is not a loss (docs/controller.md)
    ghost_tolerance: 0.02    # [m] a ray that should hit a ghost's body but reads this much further (or nothing) means the body is gone (the robot was taken away): it is forgotten
    ghost_track: 0.05    # [m] a ghost whose rays read up to this much further is moved out by that much (a dead body pushed away), not forgotten
    distrust: true    # distrust a peer whose motion, seen through this robot's own sensors (range-and-bearing and the positioning sensor), no honest agent would show: faster than honest_speed, or faster than still_speed while announcing DONE or HOLD; it is no longer waited for, and no longer counted in the centroid estimate (after the first kind) or only while it stands still (after the second) (needs the positioning sensor)
    honest_speed: 0.15    # [m/s] no honest agent drives faster than this (its fastest: 0.10) over a distrust_window
    still_speed: 0.05    # [m/s] a peer announcing DONE or HOLD moves slower than this over a distrust_window
    distrust_window: 3.0    # [s] the window over which a peer's speed is measured (long enough that noisy readings do not make a still peer look fast: 1 s did, docs/controller.md)
    refine_gain: 1.0    # tangential speed per metre of centroid error along the tangent [1/s]
    # refine_max_speed: 0.03    # set by swarm-launch (its options, the method); [m/s] top refinement speed
    refine_min_speed: 0.004    # [m/s] slowest refinement speed outside the dead band
    refine_deadband: 0.0015    # [m] centroid error (along the tangent) below which the robot stays put
    explore_error: 0.005    # [m] estimated error above which a robot with no gradient to follow (a local minimum: the error is normal to its side) explores along the payload
    explore_after: 5.0    # [s] without the estimated error falling by explore_progress, before exploring
    explore_progress: 0.001    # [m] fall of the estimated error that counts as progress
    explore_time: 12.0    # [s] longest exploration along the payload (far enough to round a corner)
    explore_min_time: 1.0    # [s] shortest exploration before a descent can end it
    explore_downhill: 2.0    # an exploration ends when going on reduces the error by this many dead bands
    explore_give_up: 2.0    # an exploration gives up when the error exceeds this factor of its start ...
    explore_give_up_margin: 0.005    # [m] ... plus this margin
    # refine_room: 0.0    # set by swarm-launch (its options, the method); [m] REFINE: a carrier slides away (at make_room_speed) from a live peer out of contact whose rim is closer than this to its own (a robot looking for a place on a full outline; 0 = never)
    # refine_push: false    # set by swarm-launch (its options, the method); REFINE: a robot that the gradient sends along the payload but a neighbour blocks says so in its broadcast; the neighbour ahead, if its own gradient does not send it the other way (whatever it does when the push makes room for a robot out of reach), makes way and says so in turn when it is blocked itself: a packed row shifts as a whole (docs/controller.md)
    push_hold: 0.05    # REFINE, ``refine_push``: a robot holds against a neighbour's push only while its own gradient along the payload (the other way) is at least this share of the estimated error; below it the error is all but normal to its side and the gradient's sign is the surface bearing's noise (a face normal to the error held two packed rows back)
    close_in_speed: 0.03    # [m/s] REFINE out of contact (pushed off, or wedged beside a dead body): speed back to the payload, or along it to a free place when a body is in the way
    # goal: [.nan, .nan]    # set by swarm-launch (its options, the method); (x, y) world-frame slot for GOTO_SLOT; empty = potential methods
    goal_tolerance: 0.004    # [m] a slot is reached within this distance
    goal_speed_gain: 0.6    # [1/s] final approach to the slot: speed = gain * distance + goal_min_speed
    goal_min_speed: 0.004    # [m/s] see goal_speed_gain
    goal_turn_first: 0.6    # [rad] on the way to a slot, a larger heading error turns in place first
    # lane_radius: 0.0    # set by swarm-launch (its options, the method); [m] radius round the CoM of the travel lane (0 = slot distance + lane_margin)
    lane_margin: 0.25    # [m] default lane radius beyond the slot's distance from the CoM
    lane: outline    # the planned methods' travel lane to a slot: 'outline' (along the payload's outline, lane_outline) or 'circle' (round the CoM, lane_radius; measured both ways in docs/controller.md)
    # lane_outline: [.nan, .nan]    # set by swarm-launch (its options, the method); [m] the payload's outline in the world frame (x0, y0, x1, y1, ...; the launcher sets it) for lane 'outline'; empty = the circle (lane_radius)
    lane_offset: 0.3051    # [m] outline lane: its distance from the payload (clear of the robots holding slots)
    lane_join: 0.12    # [m] outline lane: closer than this along it to the slot, leave it for the slot
    lane_ahead: 0.35    # [m] outline lane: how far ahead along it the steering target is
    lane_join_angle: 0.12    # [rad] farther round the CoM than this from the slot, travel along the lane
    lane_carrot: 0.35    # [rad] how far ahead round the lane the steering target is
    lane_band: 0.05    # [m] within this of the lane radius, the robot is on the lane
    lane_spiral: 0.15    # [m] inside the lane, the target is this much farther out
    goto_avoid_range: 0.15    # [m] on the way to a slot, a robot ahead closer than this (rim to rim) is avoided
    goto_avoid_weight: 1.5    # weight of that avoidance at contact
    goto_avoid_until: 0.05    # [m] no avoidance this close to the slot
    hold_band: 2.0    # HOLD corrects once the slot is farther than hold_band * goal_tolerance
    hold_turn_min: 0.01    # [m] HOLD turns in place only when farther than this
    hold_gain: 0.5    # [1/s] HOLD creep speed per metre of error
    hold_max_speed: 0.01    # [m/s] HOLD creep speed cap
    hold_turn_scale: 0.3    # HOLD heading gain as a share of turn_gain
    # hold_then_refine: false    # set by swarm-launch (its options, the method); hybrid: after every robot holds its slot, refine
    goto_give_up: 15.0    # [s] hybrid: a slot not come 1 cm closer for this long is given up (a body on it, e.g. a robot that died there): READY, then the refinement, which finds a free place along the payload; 0 = never. Closer along the way it travels: on the outline lane, round the payload
    goto_give_up_range: 0.5    # [m] hybrid: farther than this from the slot (along the way it travels), the give-up's clock stands still while a robot beside this one is on its way to its own slot (traffic, which moves on; a body on the slot stops a robot within a robot's length or two of it); 0 = the clock always runs
    hold_timeout: 30.0    # [s] hybrid: longest wait in HOLD for the others to hold their slots (a robot that never gets there must not block the rest)
    # replan: false    # set by swarm-launch (its options, the method); planned methods: when the robots change (a peer of the plan lost: silent for peer_timeout, or with relay declared lost by a robot that should hear it, witness_range; or a robot not in the plan heard), ask for a plan for the robots left and go to the new slot (the agent node asks /plan_grasp; every survivor computes the same assignment)
    replan_delay: 10.0    # [s] a re-plan's slots take effect this long after the robots heard changed: the same tick for every survivor however long the planner takes (that tick waits up to 3 s wall for a late answer), so a run stays deterministic
    # attack: ''    # set by swarm-launch (its options, the method); '' (honest) | lie (announces ready and contact, and DONE, whatever is true) | push (once in contact, drives into the payload at full speed) | drag (once in contact, drives along it at full speed)
    transport_speed: 0.3    # [m/s] TRANSPORT: forward wheel command (gripped, the wheels are a motor: force max_force x (command - speed) / max_wheel_speed; 0.3 = the wheels' top speed)
    transport_start: 60.0    # [s] sim time by which every robot that hears a goal starts the transport, whatever its state (the end of distributing for the methods that never end: REFINE); 0 = never by time
    transport_settle: 3.0    # [s] a robot in its method's end (DONE, HOLD), with every peer it hears announcing an end or TRANSPORT, for this long starts the transport
    transport_on_ready: false    # the baseline without distribution: READY -> TRANSPORT once every robot is ready
    transport_tolerance: 0.03    # [m] ARRIVED once the goal is this close to the CoM (both beacons); TRANSPORT again beyond twice this
    transport_turn_first: 0.3    # [rad] a transporting robot facing farther than this from the payload's way turns in place before driving
