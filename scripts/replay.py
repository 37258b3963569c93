#!/usr/bin/env python3
"""Same as `swarm-replay` (run it with the project's venv: .venv/bin/python scripts/replay.py ...)."""
import sys

from swarm_view.replay import main

if __name__ == "__main__":
    sys.exit(main())
