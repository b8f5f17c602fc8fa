#!/usr/bin/env bash
# Renders the comparison with VTK under a virtual display; writes the CSV and the images into
# the current folder. Usage: bench/run-render-bench.sh [--quick] [--plain-only] [--frames N]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
exe="$here/build/release/bin/idv_bench_render"
[ -x "$exe" ] || { echo "build first: cmake --build --preset release --target idv_bench_render" >&2; exit 1; }
exec xvfb-run -a -s "-screen 0 1024x768x24" "$exe" "$@"
