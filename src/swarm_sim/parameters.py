"""Every ROS parameter of the simulator node: {name: (default, description)} (pure: no rclpy). The node declares
exactly these; the launcher checks parameter files against them; ``config/sim.yaml`` lists them (a test keeps it in
sync)."""
from __future__ import annotations

from dataclasses import fields

from .config import WorldConfig

NODE = {
    "robot_names": ([""], "robot names; [''] = num_robots names '<robot_prefix><i>'"),
    "num_robots": (3, "number of robots when 'robot_names' is empty"),
    "robot_prefix": ("fb", "prefix of the generated robot names"),
    "payload_shape": ("cross", "payload preset: circle | square | cross | peanut"),
    "payload_file": ("", "JSON/YAML outline; overrides payload_shape"),
    "payload_scale": (1.0, "enlarge the payload (preset or file) this many times about its frame's origin, for "
                           "swarms larger than the presets' 10-20 robots"),
    "com": ([float("nan")], "[x, y] CoM in the payload frame; NaN = area centroid / the file's value"),
    "placement": ("cluster", "initial placement: cluster | ring | near | around (the paper's Fig. 2: one robot per sector)"),
    "near_gap": ([0.2, 0.5], "[min, max] rim-to-payload distance [m] of the near placement"),
    "initial_poses": ([float("nan")], "explicit [x0, y0, yaw0, x1, ...] (overrides placement)"),
    "seed": (0, "random seed of placement and sensor noise"),
    "tick_rate": (10.0, "ticks per simulated second [Hz]"),
    "mode": ("lockstep", "lockstep | realtime"),
    "rate_factor": (1.0, "realtime: simulated seconds per wall second"),
    "duration": (0.0, "simulated seconds to run; 0 = until stopped"),
    "external": ([""], "robots driven by a foreign controller (teleop, a navigation stack) on /<robot>/cmd_vel "
                       "(geometry_msgs/TwistStamped) instead of an agent's /<robot>/actuation; in lockstep the "
                       "simulator waits for their cmd_vel stamped with each tick (a controller on use_sim_time "
                       "answering each sensor message); in realtime every robot accepts cmd_vel"),
    "bundles": ([""], "lockstep: robots whose readings and answers travel in one swarm_msgs/Bundle per tick and "
                      "agent process, each GROUP=ROBOT,ROBOT,... (topics /swarm/bundle/GROUP/readings and /answers; "
                      "their own topics are still published whenever someone reads them); '' = per-robot topics"),
    "agent_timeout": (5.0, "lockstep: wall seconds an agent may stay silent before it is failed"),
    "startup_timeout": (60.0, "lockstep: wall seconds to wait for agents to appear and first answer"),
    "resend_period": (0.5, "lockstep: wall seconds before sensors are resent to silent agents"),
    "recorder_window": (100, "lockstep: run at most this many ticks ahead of the last tick a recorder reports "
                             "written on /swarm/recorded (swarm-record does), so that a recorder that falls behind "
                             "loses nothing; 0 = never wait for a recorder"),
    "recorder_timeout": (30.0, "lockstep: wall seconds without a report from a recorder the simulator waits for, "
                               "before it goes on without waiting (said in the log; the bag may then miss ticks)"),
    "executor": ("events", "events (rclpy EventsExecutor, 1.5x faster here) | single"),
    "raw_io": (True, "per-robot topics as serialized CDR (swarm_core.cdr), skipping rclpy's message conversion; "
                     "the bytes on the wire are the same either way"),
    "min_subscribers": (1, "before tick 0, wait for this many readers of each robot's topics (2 = its agent and a "
                           "recorder, so that a bag misses nothing)"),
    "state_subscribers": (0, "before tick 0, wait for this many readers of /swarm/state (a node that must see "
                             "every tick from tick 0 on, /clock included: wait_for_readers)"),
    "wait_for_readers": ([""], "before tick 0, wait until these nodes (e.g. recorder) read every sim topic"),
    "wait_for_viewers": ([""], "before tick 0, wait until these nodes (e.g. foxglove_view) read every scene topic "
                               "(/swarm/state, /swarm/events, /swarm/markers, /tf, /tf_static, /payload/*, the scans)"),
    "publish_tf": (True, "publish /tf (world -> <robot>/base_link, world -> payload) every tick and the latched "
                         "/tf_static (payload -> payload/com)"),
    "markers_period": (0.0, "sim seconds between scenes on /swarm/markers (visualization_msgs/MarkerArray); 0 = every "
                            "tick; negative = no scene"),
    "markers_wall_rate": (10.0, "realtime mode: at most this many scenes per wall second (0 = no cap)"),
    "slots": ([float("nan")], "planned grasp slots [x0, y0, x1, y1, ...] in world, drawn in the scene (swarm-launch "
                              "sets them for the planned methods)"),
    "goal_waypoints": ([float("nan")], "transport: the goals after the first (goal_x, goal_y), [x1, y1, x2, y2, ...] in "
                                       "world [m]: the goal beacon moves on to the next once the payload's CoM is "
                                       "within 0.1 m of the one it shows"),
    "faults": ([""], "scheduled faults, each ROBOT:KIND[=ARG]@T (swarm_sim.faults: stop, remove, "
                     "sensor=proximity|rab/drop|freeze, join[=X,Y,YAW]); e.g. ['fb3:stop@30']"),
    "faults_file": ("", "a YAML list of faults ({robot, kind, t, sensor, mode, pose}), added to 'faults'"),
    "malicious": ([""], "malicious agents as ROBOT:ATTACK (lie, push, drag; the attack itself is the agent's "
                        "'attack' parameter): flagged in /swarm/state, and push/drag ones never count as carriers"),
    "fail_rate": (0.0, "seeded random stop failures: per robot per minute (0 = none)"),
    "report_file": ("", "write a JSON report of the run's speed here at the end"),
    "startup_grace": (1.0, "wall seconds between 'all readers matched' and tick 0: a match is reported before the "
                           "reader side is ready, and early messages get lost"),
}
WORLD = {f.name: (f.default, f.metadata.get("description", "")) for f in fields(WorldConfig)
         if f.name not in ("period", "seed")}


def table() -> dict:
    return {**NODE, **WORLD}
