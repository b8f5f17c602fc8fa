# Benchmarks: side-by-side comparisons with the peers (VTK, ITK) and the accuracy/time knobs.
# They run from bench/ scripts, never as timed unit tests.
if(X11_FOUND AND GLEW_FOUND)
  find_package(VTK 9.1 QUIET COMPONENTS RenderingCore RenderingVolume RenderingOpenGL2 RenderingVolumeOpenGL2 IOImage)
endif()
if(X11_FOUND AND GLEW_FOUND AND VTK_FOUND)
  add_executable(idv_bench_render RenderVsVtk.cpp)
  target_link_libraries(idv_bench_render PRIVATE idv_app_scenes idv_bench_scenes idv_importance idv_phantoms idv_dicom idv_core_vtk
    VTK::RenderingCore VTK::RenderingVolume VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
  target_compile_definitions(idv_bench_render PRIVATE IDV_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources"
    IDV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  vtk_module_autoinit(TARGETS idv_bench_render MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
  idv_target_defaults(idv_bench_render)
endif()

# Detection against ITK's multi-scale Hessian objectness (bench/run-detection-bench.sh).
add_executable(idv_bench_detection DetectionVsItk.cpp)
target_link_libraries(idv_bench_detection PRIVATE idv_bench_scenes idv_detection idv_phantoms idv_dicom idv_core_itk)
target_compile_definitions(idv_bench_detection PRIVATE IDV_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
idv_target_defaults(idv_bench_detection)

# Visibility and VPImC costs (idv_bench_vpimc --out bench/results-vpimc.csv).
add_executable(idv_bench_vpimc VpimcCost.cpp)
target_link_libraries(idv_bench_vpimc PRIVATE idv_bench_scenes idv_importance idv_phantoms)
target_compile_definitions(idv_bench_vpimc PRIVATE IDV_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
idv_target_defaults(idv_bench_vpimc)

# idv-plot: CSV columns -> PNG line chart with Qt Charts, offscreen (the report's plots).
find_package(Qt6 6.4 QUIET COMPONENTS Widgets Charts)
if(Qt6_FOUND)
  add_executable(idv-plot plot/PlotCsv.cpp)
  target_link_libraries(idv-plot PRIVATE Qt6::Widgets Qt6::Charts)
  idv_target_defaults(idv-plot)
endif()

# Detection accuracy against time (scales, working resolution, fast path).
add_executable(idv_bench_detection_knobs DetectionKnobs.cpp)
target_link_libraries(idv_bench_detection_knobs PRIVATE idv_bench_scenes idv_detection idv_phantoms)
target_compile_definitions(idv_bench_detection_knobs PRIVATE IDV_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
idv_target_defaults(idv_bench_detection_knobs)

# Detection cost by slice thickness (the working grid against the native slices).
add_executable(idv_bench_detection_slices DetectionSliceThickness.cpp)
target_link_libraries(idv_bench_detection_slices PRIVATE idv_bench_scenes idv_detection idv_phantoms)
target_compile_definitions(idv_bench_detection_slices PRIVATE IDV_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
idv_target_defaults(idv_bench_detection_slices)

# Breast DCE: motion correction on and off, time against accuracy (#20).
add_executable(idv_bench_dce DceCost.cpp)
target_link_libraries(idv_bench_dce PRIVATE idv_bench_scenes idv_breast idv_phantoms)
idv_target_defaults(idv_bench_dce)

# Micro-benchmarks of the inner loops (Google Benchmark).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(idv_micro_bench micro/MicroBench.cpp)
  target_link_libraries(idv_micro_bench PRIVATE idv_importance idv_detection idv_views_logic benchmark::benchmark)
  idv_target_defaults(idv_micro_bench)
endif()
