# Third-party packages (Debian 12). scripts/install-deps.sh installs all of them.

find_package(TBB REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(DCMTK REQUIRED CONFIG)
# VTK's rendering modules (benchmarks only) link X11 and GLEW targets its config does not find;
# imported targets are directory-scoped, so they are found here, before VTK.
find_package(X11 QUIET)
find_package(GLEW QUIET)
find_package(OpenGL QUIET)
# Qt 6 for the workstation (views/, apps/workstation) and the report's plots.
find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets Charts Test)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOImage ImagingCore
             FiltersCore FiltersGeneral IOGeometry RenderingCore RenderingFreeType)
find_package(ITK 5.2 REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIONRRD ITKIONIFTI ITKIOMeta ITKIOGDCM
             ITKConnectedComponents ITKDistanceMap ITKBinaryMathematicalMorphology
             ITKImageFeature ITKThresholding ITKSmoothing ITKRegistrationMethodsv4 ITKMetricsv4
             ITKOptimizersv4 ITKTransform ITKImageGrid ITKImageFunction)

# ITK as an interface target without ITK_USE_FILE's global include directories.
add_library(idv_itk INTERFACE)
target_include_directories(idv_itk SYSTEM INTERFACE ${ITK_INCLUDE_DIRS})
target_link_libraries(idv_itk INTERFACE ${ITK_LIBRARIES})

if(IDV_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
