# Parameters of the simulator node (swarm_sim). Use: swarm-sim --ros-args --params-file src/swarm_bringup/config/sim.yaml
# or swarm-launch --params sim. Values shown are the defaults; SI units (m, rad, s).
swarm_sim:
  ros__parameters:
    num_robots: 3
    robot_prefix: fb            # robots fb0, fb1, ...; or set robots: [a, b, c]
    payload_shape: cross        # circle | square | cross | peanut
    payload_file: ""            # JSON/YAML outline (vertices [m], optional com); overrides payload_shape
    placement: cluster          # cluster | ring
    seed: 0
    tick_rate: 10.0             # ticks per simulated second [Hz]
    substeps: 10                # physics steps per tick
    mode: lockstep              # lockstep | realtime
    rate_factor: 1.0            # realtime: simulated seconds per wall second
    duration: 0.0               # simulated seconds; 0 = until stopped
    agent_timeout: 5.0          # wall seconds an agent may stay silent before it is marked failed
    startup_timeout: 60.0       # wall seconds for agents to appear
    startup_grace: 1.0          # wall seconds after every reader is matched, before tick 0
    executor: events            # events | single
    raw_io: true                # per-robot topics as serialized CDR (swarm_core/cdr.py): same bytes, no rclpy conversion
    max_wheel_speed: 0.3        # [m/s]
    proximity_noise: 0.0        # uniform noise amplitude on proximity readings
    rab_range: 3.0              # [m]
    rab_range_noise: 0.0        # std [m]
    rab_bearing_noise: 0.0      # std [rad]
    rab_drop: 0.0               # packet-drop probability
    rab_occlusion: false        # the payload blocks robot-to-robot range-and-bearing
    payload_mass: 20.0          # [kg]
    payload_friction_force: 200.0   # ground friction bound [N]
    payload_friction_torque: 100.0  # [N m]
    contact_tolerance: 0.02     # rim-to-payload distance that counts as carrying [m]
