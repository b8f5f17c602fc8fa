#!/usr/bin/env bash
# Runs every test, cheapest stage first, so that a mistake fails in seconds or minutes rather
# than at the end. Each stage prints its time, and a summary closes the run (also when a stage
# fails):
#   install  the missing Debian packages, the tests' own among them (scripts/install-deps.sh
#            --tests; nothing when all are there)
#   format   clang-format check of every C/C++ file against the repo's .clang-format
#   clang    clang -Werror build of the `fuzz` preset (core, dicom, phantoms, importance and the
#            fuzz targets, ASan + UBSan): clang-only warnings fail here. ITK's headers refuse
#            clang as a compiler here, so detection and the ITK adapters build with gcc only.
#   release  the `release` build (gcc, -Werror) and every ctest label on it
#   asan     the unit and phantom labels again under AddressSanitizer + UBSan (gcc)
#   fuzz     30 s of each libFuzzer target (built in the clang stage; seeds from the release build)
set -euo pipefail
cd "$(dirname "$0")/.."

declare -a summary=()
total_start=$SECONDS
current=""
stage_start=0

finish() {
  local rc=$?
  if [ -n "$current" ]; then
    summary+=("$(printf '%-8s %5d s  FAILED (exit %d)' "$current" $((SECONDS - stage_start)) "$rc")")
  fi
  echo "== stages"
  for line in "${summary[@]}"; do
    echo "   $line"
  done
  echo "   total    $((SECONDS - total_start)) s"
}
trap finish EXIT

stage() {  # name command...
  current=$1
  shift
  stage_start=$SECONDS
  echo "== stage $current"
  "$@"
  summary+=("$(printf '%-8s %5d s' "$current" $((SECONDS - stage_start)))")
  echo "== stage $current: $((SECONDS - stage_start)) s"
  current=""
}

format_check() {
  git ls-files -z '*.cpp' '*.h' '*.inl' '*.hpp' | xargs -0 clang-format --dry-run --Werror
  echo "format: $(git ls-files '*.cpp' '*.h' '*.inl' '*.hpp' | wc -l) files as .clang-format wants"
}

clang_build() {
  cmake --preset fuzz > /dev/null
  cmake --build --preset fuzz
}

release() {
  cmake --preset release > /dev/null
  cmake --build --preset release
  ctest --preset release
}

asan() {
  cmake --preset asan > /dev/null
  cmake --build --preset asan
  ctest --preset asan
}

stage install bash scripts/install-deps.sh --tests
stage format format_check
stage clang clang_build
stage release release
stage asan asan
stage fuzz bash scripts/fuzz.sh 30
