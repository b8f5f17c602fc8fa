# The fuzz targets' kept inputs replayed in every build (no libFuzzer needed): the harness is
# compiled into a test with a replay main.
idv_add_gtest(fuzz_replay_dicom_tests LABELS unit
  SOURCES FuzzReplay.cpp ${PROJECT_SOURCE_DIR}/fuzz/DicomFuzz.cpp
  DEPS idv_dicom idv_core)
target_compile_definitions(fuzz_replay_dicom_tests PRIVATE IDV_FUZZ_TARGET="dicom")
idv_add_gtest(fuzz_replay_scene_tests LABELS unit
  SOURCES FuzzReplay.cpp ${PROJECT_SOURCE_DIR}/fuzz/SceneFuzz.cpp
  DEPS idv_importance idv_core)
target_compile_definitions(fuzz_replay_scene_tests PRIVATE IDV_FUZZ_TARGET="scene"
  IDV_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
