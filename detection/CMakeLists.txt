# detection: lung mask, multi-scale Hessian blob response, candidates, probabilities (ITK for
# the lung mask's components and distance maps). No Qt, no DCMTK.
idv_add_module(detection
  SOURCES
    src/BallMorphology.cpp
    src/BlobCandidates.cpp
    src/CandidateFeatures.cpp
    src/CandidateOverlap.cpp
    src/DistanceMap.cpp
    src/Froc.cpp
    src/HessianScaleSpace.cpp
    src/LungMask.cpp
    src/NoduleDetector.cpp
    src/NoduleMeasurements.cpp
    src/ScanSuitability.cpp
    src/NoduleModel.cpp
  PUBLIC_DEPS idv_core nlohmann_json::nlohmann_json
  PRIVATE_DEPS idv_core_itk TBB::tbb)

# Mostly ITK template code (connected components, distance maps): cmake/IdvTargets.cmake.
set_source_files_properties(src/LungMask.cpp src/DistanceMap.cpp
  PROPERTIES COMPILE_OPTIONS "${IDV_ITK_UBSAN_TRIM}")
# The scale space's separable passes are multiply-adds over rows of voxels: -O3 vectorises them.
set_source_files_properties(src/HessianScaleSpace.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:RelWithDebInfo,Release>:-O3>")
