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
# ITK 5.2's neighborhood iterators (instantiated here by the connected-component filters of the
# body and the lesions) offset a null pointer while setting up (itkConstNeighborhoodIterator.hxx:
# 705), as in detection/'s lung mask: that one UBSan check is off for these two files only.
set_source_files_properties(src/BreastAnatomy.cpp src/Lesions.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=pointer-overflow")
