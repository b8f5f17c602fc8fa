# Scenes shared by idv bench and the bench/ programs.
add_library(idv_bench_scenes STATIC common/BenchScenes.cpp)
target_include_directories(idv_bench_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(idv_bench_scenes PUBLIC idv_importance PRIVATE idv_phantoms)
idv_target_defaults(idv_bench_scenes)

# Scene files resolved to voxels (phantoms, DICOM, volume files, detected findings), the
# phantom grid options and the real-CT orbit of every compositing mode: shared by idv and
# bench/RenderVsVtk.cpp.
add_library(idv_app_scenes STATIC common/SceneResolver.cpp common/PhantomOptions.cpp
  common/BenchRealCt.cpp)
target_include_directories(idv_app_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(idv_app_scenes PUBLIC idv_importance PRIVATE idv_detection idv_phantoms
  idv_dicom idv_core_itk idv_core)
idv_target_defaults(idv_app_scenes)

# apps: the idv command-line tool (and, later, the workstation host).
add_executable(idv
  idv/main.cpp
  idv/BatchCommand.cpp
  idv/BatchManifest.cpp
  idv/BenchCommand.cpp
  idv/ConvertCommand.cpp
  idv/CtInput.cpp
  idv/DceCommand.cpp
  idv/DemoCommand.cpp
  idv/DetectCommand.cpp
  idv/InfoCommand.cpp
  idv/NumberList.cpp
  idv/PacsCommand.cpp
  idv/PhantomCommand.cpp
  idv/RenderCommand.cpp
  idv/ReportCommand.cpp
  idv/SliceCommand.cpp
  idv/Summary.cpp
  idv/TerminalProgress.cpp)
target_link_libraries(idv PRIVATE idv_app_scenes idv_bench_scenes idv_report idv_reading idv_views_logic idv_importance idv_detection idv_breast idv_phantoms idv_dicom_net idv_dicom idv_core_itk idv_core CLI11::CLI11)
target_compile_definitions(idv PRIVATE IDV_VERSION="${PROJECT_VERSION}")
idv_target_defaults(idv)
# CLI11 and nlohmann-json are header-only and heavy; every command file includes both.
target_precompile_headers(idv PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <filesystem> <iostream>
  <string> <vector>)

# idv-fit-nodule-model: fits resources/detection/nodule-model.json on thorax phantoms.
add_executable(idv-fit-nodule-model fit-nodule-model/FitNoduleModel.cpp)
target_link_libraries(idv-fit-nodule-model PRIVATE idv_detection idv_phantoms idv_core CLI11::CLI11)
idv_target_defaults(idv-fit-nodule-model)

# idv-workstation: the Qt6 host; its plugins are built in plugin/.
add_executable(idv-workstation workstation/main.cpp)
target_link_libraries(idv-workstation PRIVATE idv_plugin_host Qt6::Widgets)
add_dependencies(idv-workstation idv-importance idv-slices)
idv_target_defaults(idv-workstation)
