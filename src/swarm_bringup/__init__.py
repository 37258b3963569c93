"""How users run the system: launcher, MCAP recorder, replay, experiments (and a pure offline closed loop)."""
