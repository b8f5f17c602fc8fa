# breast: breast DCE-MRI analysis (lesions of a tumour mask, their measurements and kinetics,
# subtraction, kinetic map, motion correction by ITK registration, STL surfaces for planning
# through VTK). No Qt, no DCMTK.
idv_add_module(breast
  SOURCES
    src/BreastAnatomy.cpp
    src/DceAnalysis.cpp
    src/DceSeries.cpp
    src/KineticMap.cpp
    src/Kinetics.cpp
    src/LesionMeasures.cpp
    src/Lesions.cpp
    src/MotionCorrection.cpp
    src/Subtraction.cpp
    src/SurfaceExport.cpp
  PUBLIC_DEPS idv_core nlohmann_json::nlohmann_json
  PRIVATE_DEPS idv_core_itk idv_core_vtk TBB::tbb VTK::FiltersGeneral VTK::FiltersCore VTK::IOGeometry)
# Mostly ITK template code (registration, connected components): cmake/IdvTargets.cmake.
set_source_files_properties(src/BreastAnatomy.cpp src/Lesions.cpp src/MotionCorrection.cpp
  PROPERTIES COMPILE_OPTIONS "${IDV_ITK_UBSAN_TRIM}")
