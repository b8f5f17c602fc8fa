#!/usr/bin/env bash
# Builds the libFuzzer targets (the `fuzz` preset: clang, ASan + UBSan) and runs both at once
# for SECONDS each (default 60), seeded with the kept regression inputs,
# small files of ../shared/data (when present) and a small phantom written as DICOM. A crash
# input is written to build/fuzz/findings/ and the script fails; keep it under
# tests/fuzz-regressions/<target>/ once fixed.
#   bash scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
cmake --preset fuzz > /dev/null
cmake --build --preset fuzz
run=build/fuzz/run
findings=build/fuzz/findings
mkdir -p "$run" "$findings"
seeds_dicom="$run/seeds-dicom"
seeds_scene="$run/seeds-scene"
rm -rf "$seeds_dicom" "$seeds_scene"
mkdir -p "$seeds_dicom" "$seeds_scene" "$run/corpus-dicom" "$run/corpus-scene"
# DICOM seeds: first byte 0 = a file, 1 = a DICOMDIR (see fuzz/DicomFuzz.cpp).
n=0
add_dicom() {  # flag file
  n=$((n + 1))
  { printf "\\x$1"; cat "$2"; } > "$seeds_dicom/seed-$n"
}
if [ -d ../shared/data/pydicom-data ]; then
  while IFS= read -r f; do add_dicom 00 "$f"; done < <(find ../shared/data -name '*.dcm' -size -40k | sort | head -40)
else
  echo "fuzz.sh: ../shared/data is absent: seeding from a phantom and the kept inputs only"
fi
phantom="$run/phantom"
rm -rf "$phantom"
./build/release/bin/idv phantom thorax --out "$phantom" --size 96x96x12 --spacing 3.75,3.75,13 > /dev/null
while IFS= read -r f; do add_dicom 00 "$f"; done < <(find "$phantom" -type f ! -name '*.json' | sort | head -6)
# A DICOMDIR naming two of them (the harness writes it alone: its files are then missing).
dd="$run/dicomdir"
rm -rf "$dd" && mkdir -p "$dd"
i=0
while IFS= read -r f; do i=$((i + 1)); cp "$f" "$dd/IM$i"; done < <(find "$phantom" -type f ! -name '*.json' | sort | head -2)
(cd "$dd" && dcmmkdir -q +I IM1 IM2) && add_dicom 01 "$dd/DICOMDIR"
cp tests/fuzz-regressions/dicom/* "$seeds_dicom/" 2>/dev/null || true
rm -f "$seeds_dicom/README.md"
cp resources/scenes/*.json "$seeds_scene/"
cp tests/fuzz-regressions/scene/* "$seeds_scene/" 2>/dev/null || true
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp"
common=(-max_total_time="$seconds" -timeout=20 -rss_limit_mb=3072 -print_final_stats=1)
./build/fuzz/bin/idv_fuzz_dicom "${common[@]}" -max_len=65536 -artifact_prefix="$findings/dicom-" \
  "$run/corpus-dicom" "$seeds_dicom" > "$run/dicom.log" 2>&1 &
dicom=$!
./build/fuzz/bin/idv_fuzz_scene "${common[@]}" -max_len=4096 -dict=fuzz/scene.dict \
  -artifact_prefix="$findings/scene-" "$run/corpus-scene" "$seeds_scene" > "$run/scene.log" 2>&1 &
scene=$!
status=0
wait $dicom || status=1
wait $scene || status=1
for t in dicom scene; do
  echo "== idv_fuzz_$t: $(grep -E '^#[0-9]+.*(DONE|pulse)' "$run/$t.log" | tail -1)"
  grep -E 'stat::number_of_executed_units|stat::peak_rss_mb' "$run/$t.log" || true
done
if [ $status -ne 0 ]; then
  echo "fuzz.sh: a fuzzer found a problem; see $run/*.log and $findings/" >&2
  tail -n 40 "$run/dicom.log" "$run/scene.log" >&2
fi
exit $status
