# Every parameter of the simulator node (swarm_sim), with its default; SI units (m, rad, s).
# Use: swarm-launch --params sim, or swarm-sim --ros-args --params-file PATH. Written by
# 'make config' (swarm_bringup.parameters); a test keeps it in sync.
swarm_sim:
  ros__parameters:
    # robot_names: [""]    # set by swarm-launch (its options, the method); robot names; [''] = num_robots names '<robot_prefix><i>'
    # num_robots: 3    # set by swarm-launch (its options, the method); number of robots when 'robot_names' is empty
    # robot_prefix: fb    # set by swarm-launch (its options, the method); prefix of the generated robot names
    # payload_shape: cross    # set by swarm-launch (its options, the method); payload preset: circle | square | cross | peanut
    # payload_file: ''    # set by swarm-launch (its options, the method); JSON/YAML outline; overrides payload_shape
    # payload_scale: 1.0    # set by swarm-launch (its options, the method); enlarge the payload (preset or file) this many times about its frame's origin, for swarms larger than the presets' 10-20 robots
    com: [.nan]    # [x, y] CoM in the payload frame; NaN = area centroid / the file's value
    placement: cluster    # initial placement: cluster | ring | near | around (the paper's Fig. 2: one robot per sector)
    near_gap: [0.2, 0.5]    # [min, max] rim-to-payload distance [m] of the near placement
    # initial_poses: [.nan]    # set by swarm-launch (its options, the method); explicit [x0, y0, yaw0, x1, ...] (overrides placement)
    # seed: 0    # set by swarm-launch (its options, the method); random seed of placement and sensor noise
    # tick_rate: 10.0    # set by swarm-launch (its options, the method); ticks per simulated second [Hz]
    # mode: lockstep    # set by swarm-launch (its options, the method); lockstep | realtime
    # rate_factor: 1.0    # set by swarm-launch (its options, the method); realtime: simulated seconds per wall second
    # duration: 0.0    # set by swarm-launch (its options, the method); simulated seconds to run; 0 = until stopped
    # external: [""]    # set by swarm-launch (its options, the method); robots driven by a foreign controller (teleop, a navigation stack) on /<robot>/cmd_vel (geometry_msgs/TwistStamped) instead of an agent's /<robot>/actuation; in lockstep the simulator waits for their cmd_vel stamped with each tick (a controller on use_sim_time answering each sensor message); in realtime every robot accepts cmd_vel
    bundles: [""]    # lockstep: robots whose readings and answers travel in one swarm_msgs/Bundle per tick and agent process, each GROUP=ROBOT,ROBOT,... (topics /swarm/bundle/GROUP/readings and /answers; their own topics are still published whenever someone reads them); '' = per-robot topics
    agent_timeout: 5.0    # lockstep: wall seconds an agent may stay silent before it is failed
    # startup_timeout: 60.0    # set by swarm-launch (its options, the method); lockstep: wall seconds to wait for agents to appear and first answer
    resend_period: 0.5    # lockstep: wall seconds before sensors are resent to silent agents
    recorder_window: 100    # lockstep: run at most this many ticks ahead of the last tick a recorder reports written on /swarm/recorded (swarm-record does), so that a recorder that falls behind loses nothing; 0 = never wait for a recorder
    recorder_timeout: 30.0    # lockstep: wall seconds without a report from a recorder the simulator waits for, before it goes on without waiting (said in the log; the bag may then miss ticks)
    # executor: events    # set by swarm-launch (its options, the method); events (rclpy EventsExecutor, 1.5x faster here) | single
    raw_io: true    # per-robot topics as serialized CDR (swarm_core.cdr), skipping rclpy's message conversion; the bytes on the wire are the same either way
    # min_subscribers: 1    # set by swarm-launch (its options, the method); before tick 0, wait for this many readers of each robot's topics (2 = its agent and a recorder, so that a bag misses nothing)
    # state_subscribers: 0    # set by swarm-launch (its options, the method); before tick 0, wait for this many readers of /swarm/state (a node that must see every tick from tick 0 on, /clock included: wait_for_readers)
    # wait_for_readers: [""]    # set by swarm-launch (its options, the method); before tick 0, wait until these nodes (e.g. recorder) read every sim topic
    # wait_for_viewers: [""]    # set by swarm-launch (its options, the method); before tick 0, wait until these nodes (e.g. foxglove_view) read every scene topic (/swarm/state, /swarm/events, /swarm/markers, /tf, /tf_static, /payload/*, the scans)
    publish_tf: true    # publish /tf (world -> <robot>/base_link, world -> payload) every tick and the latched /tf_static (payload -> payload/com)
    markers_period: 0.0    # sim seconds between scenes on /swarm/markers (visualization_msgs/MarkerArray); 0 = every tick; negative = no scene
    markers_wall_rate: 10.0    # realtime mode: at most this many scenes per wall second (0 = no cap)
    # slots: [.nan]    # set by swarm-launch (its options, the method); planned grasp slots [x0, y0, x1, y1, ...] in world, drawn in the scene (swarm-launch sets them for the planned methods)
    # goal_waypoints: [.nan]    # set by swarm-launch (its options, the method); transport: the goals after the first (goal_x, goal_y), [x1, y1, x2, y2, ...] in world [m]: the goal beacon moves on to the next once the payload's CoM is within 0.1 m of the one it shows
    # faults: [""]    # set by swarm-launch (its options, the method); scheduled faults, each ROBOT:KIND[=ARG]@T (swarm_sim.faults: stop, remove, sensor=proximity|rab/drop|freeze, join[=X,Y,YAW]); e.g. ['fb3:stop@30']
    # faults_file: ''    # set by swarm-launch (its options, the method); a YAML list of faults ({robot, kind, t, sensor, mode, pose}), added to 'faults'
    # malicious: [""]    # set by swarm-launch (its options, the method); malicious agents as ROBOT:ATTACK (lie, push, drag; the attack itself is the agent's 'attack' parameter): flagged in /swarm/state, and push/drag ones never count as carriers
    # fail_rate: 0.0    # set by swarm-launch (its options, the method); seeded random stop failures: per robot per minute (0 = none)
    report_file: ''    # write a JSON report of the run's speed here at the end
    startup_grace: 1.0    # wall seconds between 'all readers matched' and tick 0: a match is reported before the reader side is ready, and early messages get lost
    substeps: 10    # physics steps per tick
    payload_mass: .nan    # payload mass [kg]; NaN = its area times payload_density
    payload_density: 40.0    # payload mass per area [kg/m^2] when payload_mass is NaN (40: the presets weigh 20-31 kg)
    # ground_friction: 1.0    # set by swarm-launch (its options, the method); Coulomb friction coefficient between the payload and the ground
    payload_friction_force: .nan    # ground friction bound on the payload [N]; NaN = ground_friction x mass x g
    payload_friction_torque: .nan    # ground friction torque bound on the payload [N m]; NaN = ground_friction x mass x g x the mean distance of its area from the CoM (a plate pressing evenly on the ground)
    # friction_points: 0    # set by swarm-launch (its options, the method); 0: the payload's ground friction is one pivot and one gear joint at the CoM (static bounds, force and torque apart); N > 0: the payload's area as about N points, each resisting its own sliding with its share of the friction bound (a plate's Coulomb friction, translation and rotation coupled; transport runs)
    robot_surface_friction: 0.2    # pymunk friction coefficient of robot shapes (pairs multiply)
    payload_surface_friction: 0.2    # pymunk friction coefficient of the payload's shapes
    max_force: 15.0    # largest force a foot-bot's drive exerts [N]
    max_torque: 150.0    # largest torque a foot-bot's drive exerts [N m]
    max_wheel_speed: 0.3    # wheel speed limit [m/s]
    contact_tolerance: 0.02    # rim-to-payload distance that still counts as carrying (gripper reach) [m]
    collision_slop: 0.001    # pymunk collision slop [m] (its default 0.1 is 10 cm in metre units)
    proximity_noise: 0.0    # amplitude of uniform noise added to proximity readings
    rab_range: 3.0    # range-and-bearing range [m]
    # beacon_range: 0.0    # set by swarm-launch (its options, the method); range [m] at which the payload's CoM beacon is heard; 0 = rab_range (a large payload's beacon must reach its rim: swarm-launch sets it when it scales a preset up)
    rab_range_noise: 0.0    # std of Gaussian range noise [m]
    rab_bearing_noise: 0.0    # std of Gaussian bearing noise [rad]
    rab_drop: 0.0    # probability that one range-and-bearing packet is lost
    rab_occlusion: false    # the payload blocks robot-to-robot range-and-bearing lines of sight
    # goal_x: .nan    # set by swarm-launch (its options, the method); [m] world x of the transport goal's beacon (sender 'goal'); NaN = no goal (issue #28)
    # goal_y: .nan    # set by swarm-launch (its options, the method); [m] world y of the transport goal's beacon
    goal_range: 0.0    # range [m] at which the goal beacon is heard; 0 = everywhere (a lighthouse on the goal)
    # publish_odom: false    # set by swarm-launch (its options, the method); run the positioning sensor /<robot>/odom (the planned methods need it)
