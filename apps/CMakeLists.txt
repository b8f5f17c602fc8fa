# apps: the idv command-line tool (and, later, the workstation host).
add_executable(idv
  idv/main.cpp
  idv/PhantomCommand.cpp
  idv/DemoCommand.cpp
  idv/InfoCommand.cpp
  idv/ConvertCommand.cpp
  idv/TerminalProgress.cpp
  idv/Summary.cpp)
target_link_libraries(idv PRIVATE idv_phantoms idv_dicom idv_core_itk idv_core CLI11::CLI11)
target_compile_definitions(idv PRIVATE IDV_VERSION="${PROJECT_VERSION}")
idv_target_defaults(idv)
