"""Decentralized foot-bot agent: the paper's artificial-potential state machine.

Pure core: :mod:`.controller` (the state machine, Eq. 1, Eq. 2, refinement, slot following) and :mod:`.protocol`
(what robots put in their range-and-bearing data). ROS plumbing: :mod:`.node`.
"""
