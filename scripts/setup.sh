#!/usr/bin/env bash
# Sets up a Debian 12 machine for idv and builds it: installs the missing packages
# (scripts/install-deps.sh), configures the `release` CMake preset and builds everything.
# Safe to run again: it installs nothing that is there and rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release
