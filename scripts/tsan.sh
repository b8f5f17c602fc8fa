#!/usr/bin/env bash
# ThreadSanitizer run of the concurrent code: the renderer's tiles (importance_tests), the
# detection's scale space, lung mask and candidate loops (detection_unit_tests, and
# detection_phantom_tests' lung masks), the DICOM scanner's and loader's parallel header reads
# and slice decoding (dicom_import_tests) -- every parallel loop goes through core/Parallel.h,
# which uses std::threads in TSan builds -- the 3D view's render thread with its cancel and pick
# requests (view3d_tests), the host's job runner (plugin_host_tests) and dicom/net's C-MOVE
# destination, a storage SCP on its own thread while the move is asked (pacs_orthanc_tests,
# against Orthanc; skipped where it is not installed). Qt and oneTBB are not instrumented; scripts/tsan.supp names what is
# suppressed in them and why. Exits non-zero on any report.
#   bash scripts/tsan.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset tsan > /dev/null
cmake --build --preset tsan
export TSAN_OPTIONS="suppressions=$PWD/scripts/tsan.supp halt_on_error=0 exitcode=66 second_deadlock_stack=1"
export QT_QPA_PLATFORM=offscreen
# ITK's filters (the lung mask's components and distance maps) on the calling thread: its pool
# joins inside the uninstrumented libITKCommon, so TSan would report every filter's output as a
# race (323 reports in detection_unit_tests with the pool, 0 without). idv's own loops keep
# their threads.
export ITK_GLOBAL_DEFAULT_NUMBER_OF_THREADS=1
status=0
# plugin_host_tests: the job runner and the plugin registry (the host-window cases write
# phantoms through the idv CLI, which is what the release and asan runs cover).
# detection_phantom_tests: the lung masks (the 1 mm working-grid case takes minutes under TSan).
declare -A filter=([importance_tests]='*' [view3d_tests]='*' [plugin_host_tests]='JobRunner.*:PluginRegistry.*Refused*:PluginRegistry.DefaultFolders*'
  [detection_unit_tests]='*' [detection_phantom_tests]='LungMask*' [dicom_import_tests]='*'
  [pacs_orthanc_tests]='*')
for t in importance_tests view3d_tests plugin_host_tests detection_unit_tests detection_phantom_tests dicom_import_tests pacs_orthanc_tests; do
  echo "== $t"
  if ! "build/tsan/bin/$t" --gtest_brief=1 --gtest_filter="${filter[$t]}" 2> "build/tsan/$t.tsan.log"; then
    status=1
  fi
  reports=$(grep -c "WARNING: ThreadSanitizer" "build/tsan/$t.tsan.log" || true)
  echo "   ThreadSanitizer reports: $reports"
  [ "$reports" = "0" ] || { status=1; grep -A12 "WARNING: ThreadSanitizer" "build/tsan/$t.tsan.log" | head -60; }
done
exit $status
