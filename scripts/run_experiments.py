#!/usr/bin/env python3
"""Same as `swarm-experiments` (run it with the project's venv: .venv/bin/python scripts/run_experiments.py ...)."""
import sys

from swarm_studies.experiments import main

if __name__ == "__main__":
    sys.exit(main())
