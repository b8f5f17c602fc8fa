# core: the volume model (Geometry, Volume<T>, LabelVolume, Volume4D, Finding and its JSON file).
# No Qt, no DCMTK.
idv_add_module(core
  SOURCES src/Geometry.cpp src/LabelVolume.cpp src/Finding.cpp src/FindingsJson.cpp
          src/StagedPath.cpp src/Progress.cpp src/RegionAxes.cpp src/ResourceDir.cpp
          src/VoxelBuffer.cpp src/MemoryPolicy.cpp
  PUBLIC_DEPS TBB::tbb nlohmann_json::nlohmann_json)
# The build tree's fallback for resourceDir(); an install finds <prefix>/share/idv instead.
set_source_files_properties(src/ResourceDir.cpp PROPERTIES
  COMPILE_DEFINITIONS IDV_SOURCE_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")

# Zero-copy adapters, kept as separate targets so modules that need neither toolkit do not
# pay for their headers.
add_library(idv_core_itk itk/src/ItkImageIo.cpp)
add_library(idv::core_itk ALIAS idv_core_itk)
target_include_directories(idv_core_itk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/itk/include)
target_link_libraries(idv_core_itk PUBLIC idv_core idv_itk)
idv_target_defaults(idv_core_itk)
# ITK's image IO templates: cmake/IdvTargets.cmake.
set_source_files_properties(itk/src/ItkImageIo.cpp PROPERTIES COMPILE_OPTIONS "${IDV_ITK_UBSAN_TRIM}")

add_library(idv_core_vtk INTERFACE)
add_library(idv::core_vtk ALIAS idv_core_vtk)
target_include_directories(idv_core_vtk INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/vtk/include)
target_link_libraries(idv_core_vtk INTERFACE idv_core VTK::CommonCore VTK::CommonDataModel)
