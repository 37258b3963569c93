"""Grasp planners: OddRuGS (the paper's graph search) and an exact planner with a proof of optimality.

Pure core: :mod:`.problem` (validation, objectives through :mod:`swarm_core.support`), :mod:`.oddrugs`,
:mod:`.exact`, :mod:`.plan` (one entry point for both). ROS: :mod:`.node` (the ``/plan_grasp`` service) and
:mod:`.cli` (``swarm-plan``).
"""
