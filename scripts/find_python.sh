#!/usr/bin/env bash
# Print a CPython 3.10-3.12 interpreter for the venv (the ROS 2 Jazzy wheels exist only for those), or explain.
set -u
for cand in ${PYTHON:-} python3 python3.12 python3.11 python3.10; do
  command -v "$cand" >/dev/null 2>&1 || continue
  if "$cand" -c 'import sys, venv; sys.exit(0 if (3, 10) <= sys.version_info[:2] <= (3, 12) else 1)' 2>/dev/null; then
    command -v "$cand"; exit 0
  fi
done
echo "error: no CPython 3.10, 3.11 or 3.12 with the venv module found." >&2
echo "  The ROS 2 Jazzy wheels exist only for those (x86_64). Install one, e.g." >&2
echo "  'sudo apt install python3.12 python3.12-venv' (Ubuntu 24.04) or 'sudo apt install python3 python3-venv' (Debian 12)," >&2
echo "  or point PYTHON=/path/to/python3.x at one." >&2
exit 1
