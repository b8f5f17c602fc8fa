#!/usr/bin/env bash
# Detection against ITK, side by side on the same thorax phantoms (512x512x198 at
# 0.68 x 0.68 x 2.0 mm, noise and partial volume; seeds not used to fit the model).
# Usage: bench/run-detection-bench.sh [SCANS] [OUT_DIR]   (default 2 scans, bench/)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="$here/build/release/bin"
scans="${1:-2}"
out="${2:-$here/bench}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
files=()
for n in $(seq 1 "$scans"); do
  seed=$((200 + n))
  "$bin/idv" phantom thorax --seed "$seed" --size 512x512x198 --spacing 0.68,0.68,2.0 \
    --effects noise,pve --out "$work/ct-$seed" > /dev/null
  for method in ours itk; do
    "$bin/idv_bench_detection" run --method "$method" --ct "$work/ct-$seed/CT" \
      --truth "$work/ct-$seed/truth.json" --out "$work/$method-$seed.json"
    files+=("$work/$method-$seed.json")
  done
done
"$bin/idv_bench_detection" summarise --out "$out/results-detection-vs-itk.csv" "${files[@]}"
