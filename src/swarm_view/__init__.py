"""Seeing a run: figures and animations (:mod:`.figures`), the Foxglove live view and its layout
(:mod:`.foxglove_view`, :mod:`.foxglove_bridge`), and replaying a bag (:mod:`.replay`).
"""
