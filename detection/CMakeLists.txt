# detection: lung mask, multi-scale Hessian blob response, candidates, probabilities (ITK for
# the lung mask's components and distance maps). No Qt, no DCMTK.
idv_add_module(detection
  SOURCES
    src/BlobCandidates.cpp
    src/CandidateFeatures.cpp
    src/Froc.cpp
    src/FindingsJson.cpp
    src/HessianScaleSpace.cpp
    src/LungMask.cpp
    src/NoduleDetector.cpp
    src/NoduleModel.cpp
  PUBLIC_DEPS idv_core nlohmann_json::nlohmann_json
  PRIVATE_DEPS idv_core_itk TBB::tbb)
