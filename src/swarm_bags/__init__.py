"""Runs as MCAP bags: the recorder node (every topic into one rosbag2-compatible file with the run's provenance) and
the pure bag reading and summaries (:mod:`.bag`) that every metric after a run is computed from.
"""
