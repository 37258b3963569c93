"""Pure code shared by every node: payload shapes, support metrics, load shares, foot-bot constants, units.

Nothing here imports rclpy. Every metric of the project (CoM error, viability, stability margin, load shares) is
implemented once, in :mod:`swarm_core.support`, and used by the simulator, the planner, replay and experiments.
"""
