# libFuzzer targets (clang only; the `fuzz` preset): the DICOM reader (file and DICOMDIR) and
# the scene JSON parser with the renderer behind it. scripts/fuzz.sh builds them, seeds them
# from ../shared/data, phantom files and the kept inputs, and runs each for a given time; every
# crash input found is kept under tests/fuzz-regressions/ and replayed by the fuzz_regression
# tests in every build.
add_executable(idv_fuzz_dicom DicomFuzz.cpp)
target_link_libraries(idv_fuzz_dicom PRIVATE idv_dicom idv_core)
add_executable(idv_fuzz_scene SceneFuzz.cpp)
target_link_libraries(idv_fuzz_scene PRIVATE idv_importance idv_core)
foreach(t idv_fuzz_dicom idv_fuzz_scene)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  idv_target_defaults(${t})
endforeach()
