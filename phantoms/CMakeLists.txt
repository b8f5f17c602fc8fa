# phantoms: synthetic thorax CT and breast DCE-MRI with ground truth, written as DICOM.
idv_add_module(phantoms
  SOURCES
    src/AnalyticScenes.cpp
    src/BreastPhantom.cpp
    src/Effects.cpp
    src/Kinetics.cpp
    src/PhantomWriter.cpp
    src/Shapes.cpp
    src/ThoraxAnatomy.cpp
    src/ThoraxPhantom.cpp
    src/Truth.cpp
  PUBLIC_DEPS idv_core idv_dicom nlohmann_json::nlohmann_json
  PRIVATE_DEPS TBB::tbb)
