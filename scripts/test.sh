#!/usr/bin/env bash
# Runs every test: all ctest labels on the release build, then the unit and phantom labels
# again under AddressSanitizer + UndefinedBehaviorSanitizer (the asan preset), then a 30-second
# smoke of each libFuzzer target (clang, scripts/fuzz.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
ctest --preset release
cmake --preset asan > /dev/null
cmake --build --preset asan
ctest --preset asan
bash scripts/fuzz.sh 30
