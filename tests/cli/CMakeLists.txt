# The suites that drive the `idv` program are NOT_SANITIZED: under ASan they made the sanitizer
# stage build the whole CLI (a quarter of its compile time) to re-test libraries whose own suites
# run there; the release stage runs them, the fuzz stage covers the parsers they reach.
idv_add_gtest(cli_tests LABELS unit NOT_SANITIZED
  SOURCES CliTest.cpp
  DEPS idv_dicom nlohmann_json::nlohmann_json)
add_dependencies(cli_tests idv)
idv_add_gtest(cli_default_phantom_tests LABELS "phantom;slow"
  SOURCES DefaultPhantomTest.cpp
  DEPS idv_dicom idv_importance)
add_dependencies(cli_default_phantom_tests idv)
idv_add_gtest(seg_export_tests LABELS phantom NOT_SANITIZED
  SOURCES SegExportTest.cpp
  DEPS idv_core)
add_dependencies(seg_export_tests idv)
idv_add_gtest(dce_cli_tests LABELS phantom NOT_SANITIZED
  SOURCES DceCliTest.cpp
  DEPS nlohmann_json::nlohmann_json)
add_dependencies(dce_cli_tests idv)
idv_add_gtest(dce_realdata_tests LABELS realdata
  SOURCES DceRealDataTest.cpp
  DEPS idv_core_itk nlohmann_json::nlohmann_json)
add_dependencies(dce_realdata_tests idv)
idv_add_gtest(render_cli_tests LABELS phantom NOT_SANITIZED
  SOURCES RenderCliTest.cpp ../support/GoldenImage.cpp
  DEPS idv_importance nlohmann_json::nlohmann_json)
add_dependencies(render_cli_tests idv)
# `idv bench --quick` produces its report (a smoke test: no timing assertions).
idv_add_gtest(bench_smoke_tests LABELS slow
  SOURCES BenchSmokeTest.cpp
  DEPS nlohmann_json::nlohmann_json)
add_dependencies(bench_smoke_tests idv)
if(IDV_BUILD_BENCH)
  add_dependencies(bench_smoke_tests idv_bench_render idv_bench_detection idv_bench_vpimc
    idv_bench_detection_knobs idv_bench_detection_slices idv_bench_dce)
  if(TARGET idv_micro_bench)
    add_dependencies(bench_smoke_tests idv_micro_bench)
  endif()
  if(TARGET idv-plot)
    add_dependencies(bench_smoke_tests idv-plot)
  endif()
endif()
# The reading flow on LIDC-IDRI-0001: detect, decide, report (SR, SEG, HTML), bad readings.
idv_add_gtest(report_flow_tests LABELS realdata
  SOURCES ReportFlowTest.cpp
  DEPS idv_reading idv_dicom)
add_dependencies(report_flow_tests idv)
# The install layout and the Debian package (#22): cmake --install and cpack of this build tree.
idv_add_gtest(install_tests LABELS slow NOT_SANITIZED
  SOURCES InstallTest.cpp
  DEPS idv_core)
target_compile_definitions(install_tests PRIVATE IDV_BUILD_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(install_tests idv idv-workstation idv-fit-nodule-model idv-importance idv-slices)
if(TARGET idv-plot)
  add_dependencies(install_tests idv-plot)
endif()
# `idv pacs` against Orthanc on 127.0.0.1 (started by the test): find, get, detect, report, send.
idv_add_gtest(pacs_cli_tests LABELS phantom NOT_SANITIZED
  SOURCES PacsCliTest.cpp
  DEPS idv_core idv_reading nlohmann_json::nlohmann_json)
add_dependencies(pacs_cli_tests idv)
# `idv batch`, the Snakemake workflow and Orthanc's routing script of deploy/.
idv_add_gtest(batch_tests LABELS phantom NOT_SANITIZED
  SOURCES BatchTest.cpp
  DEPS idv_core nlohmann_json::nlohmann_json)
add_dependencies(batch_tests idv)
