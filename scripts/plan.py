#!/usr/bin/env python3
"""Same as `swarm-plan` (run it with the project's venv: .venv/bin/python scripts/plan.py ...)."""
import sys

from oddrugs_planner.cli import main

if __name__ == "__main__":
    sys.exit(main())
