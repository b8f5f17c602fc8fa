# detection: lung mask, multi-scale Hessian blob response, candidates, probabilities (ITK for
# the lung mask's components and distance maps). No Qt, no DCMTK.
idv_add_module(detection
  SOURCES
    src/BallMorphology.cpp
    src/BlobCandidates.cpp
    src/CandidateFeatures.cpp
    src/Froc.cpp
    src/HessianScaleSpace.cpp
    src/LungMask.cpp
    src/NoduleDetector.cpp
    src/NoduleMeasurements.cpp
    src/ScanSuitability.cpp
    src/NoduleModel.cpp
  PUBLIC_DEPS idv_core nlohmann_json::nlohmann_json
  PRIVATE_DEPS idv_core_itk TBB::tbb)

# ITK 5.2's neighborhood iterators (instantiated here by the lung mask's connected components
# and morphology) offset a null pointer while setting up (itkConstNeighborhoodIterator.hxx:705):
# third-party code, so that one UBSan check is off for this file only; ASan and every other
# UBSan check stay on.
set_source_files_properties(src/LungMask.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=pointer-overflow")
# The scale space's separable passes are multiply-adds over rows of voxels: -O3 vectorises them.
set_source_files_properties(src/HessianScaleSpace.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:RelWithDebInfo,Release>:-O3>")
