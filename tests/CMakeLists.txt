# GoogleTest suites. Labels: unit, phantom, gui, realdata, slow (ctest -L <label>).
include(GoogleTest)

# idv_needs_itk(<target> <out>): whether <target> links ITK (idv_itk), directly or through the
# libraries it links. ITK's headers build with gcc only here, so the sanitizer suites that need
# ITK are built by the gcc `asan` preset and the others by the clang `fuzz` preset.
function(idv_needs_itk target out)
  set(pending ${target})
  set(seen "")
  set(result OFF)
  while(pending)
    list(POP_FRONT pending t)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" t "${t}")
    if(t IN_LIST seen OR NOT TARGET ${t})
      continue()
    endif()
    list(APPEND seen ${t})
    if(t STREQUAL "idv_itk")
      set(result ON)
      break()
    endif()
    get_target_property(type ${t} TYPE)
    get_target_property(iface ${t} INTERFACE_LINK_LIBRARIES)
    if(iface)
      list(APPEND pending ${iface})
    endif()
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(direct ${t} LINK_LIBRARIES)
      if(direct)
        list(APPEND pending ${direct})
      endif()
    endif()
  endwhile()
  set(${out} ${result} PARENT_SCOPE)
endfunction()

# idv_add_gtest(<name> LABELS ... SOURCES ... DEPS ... [NOT_SANITIZED])
# NOT_SANITIZED: a unit or phantom suite the sanitizer stage does not build (CI time: the
# suite's Qt widget library or the `idv` program costs minutes to build instrumented, for code
# other sanitized suites already reach; the release stage runs it).
function(idv_add_gtest name)
  cmake_parse_arguments(ARG "NOT_SANITIZED" "" "LABELS;SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE
    IDV_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    IDV_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data"
    IDV_CLI="$<TARGET_FILE:idv>")
  idv_target_defaults(${name})
  # The sanitizer preset builds only the suites it runs (unit and phantom, not slow).
  if(("unit" IN_LIST ARG_LABELS OR "phantom" IN_LIST ARG_LABELS) AND NOT "slow" IN_LIST ARG_LABELS
     AND NOT ARG_NOT_SANITIZED)
    idv_needs_itk(${name} needs_itk)
    if(needs_itk)
      set_property(GLOBAL APPEND PROPERTY IDV_SANITIZER_SUITES_ITK ${name})
    else()
      set_property(GLOBAL APPEND PROPERTY IDV_SANITIZER_SUITES_PLAIN ${name})
    endif()
  endif()
  gtest_discover_tests(${name}
    PROPERTIES LABELS "${ARG_LABELS}"
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(unit)
add_subdirectory(phantom)
add_subdirectory(cli)
add_subdirectory(dicom)
add_subdirectory(importance)
add_subdirectory(detection)
add_subdirectory(breast)
add_subdirectory(reading)
add_subdirectory(views)
add_subdirectory(plugin)
add_subdirectory(pacs)

add_subdirectory(fuzz)

# The unit and phantom suites (not slow) the sanitizer builds run, in two sets:
#   sanitizer_itk_suites    the suites that link ITK: the gcc `asan` preset builds these
#   sanitizer_plain_suites  the others: the clang `fuzz` preset (ASan + UBSan) builds these, so
#                           CI compiles each instrumented library once
#   unit_phantom_tests      both (a gcc ASan build of every such suite)
get_property(itk_suites GLOBAL PROPERTY IDV_SANITIZER_SUITES_ITK)
get_property(plain_suites GLOBAL PROPERTY IDV_SANITIZER_SUITES_PLAIN)
add_custom_target(sanitizer_itk_suites)
add_dependencies(sanitizer_itk_suites ${itk_suites})
add_custom_target(sanitizer_plain_suites)
add_dependencies(sanitizer_plain_suites ${plain_suites})
add_custom_target(unit_phantom_tests)
add_dependencies(unit_phantom_tests sanitizer_itk_suites sanitizer_plain_suites)
message(STATUS "idv: sanitizer suites with ITK: ${itk_suites}")
message(STATUS "idv: sanitizer suites without ITK: ${plain_suites}")
