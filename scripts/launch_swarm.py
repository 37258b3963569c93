#!/usr/bin/env python3
"""Same as `swarm-launch` (run it with the project's venv: .venv/bin/python scripts/launch_swarm.py ...)."""
import sys

from swarm_bringup.launch import main

if __name__ == "__main__":
    sys.exit(main())
