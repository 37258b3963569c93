#!/usr/bin/env bash
# The swarm_msgs interfaces are generated and compiled by rosidl: that needs a C/C++ compiler and CMake >= 3.21.
set -u
missing=()
command -v gcc >/dev/null 2>&1 || command -v cc >/dev/null 2>&1 || missing+=("a C compiler (gcc)")
command -v g++ >/dev/null 2>&1 || command -v c++ >/dev/null 2>&1 || missing+=("a C++ compiler (g++)")
if command -v cmake >/dev/null 2>&1; then
  v=$(cmake --version | head -1 | sed 's/[^0-9.]*//'); maj=${v%%.*}; rest=${v#*.}; min=${rest%%.*}
  if [ "$maj" -lt 3 ] || { [ "$maj" -eq 3 ] && [ "$min" -lt 21 ]; }; then missing+=("CMake >= 3.21 (found $v)"); fi
else
  missing+=("CMake >= 3.21")
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "error: building the swarm_msgs interfaces needs: ${missing[*]}." >&2
  echo "  On Debian/Ubuntu: sudo apt install build-essential cmake" >&2
  exit 1
fi
