# GoogleTest suites. Labels: unit, phantom, gui, realdata, slow (ctest -L <label>).
include(GoogleTest)

# What the suites share, compiled once rather than once per suite: temporary folders, running
# programs, the test Orthanc. It also carries the suites' precompiled header (GoogleTest and
# the standard headers most test files include), which every suite reuses.
add_library(idv_test_support STATIC support/TestSupport.cpp support/OrthancServer.cpp)
target_include_directories(idv_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(idv_test_support PUBLIC GTest::gtest)
target_precompile_headers(idv_test_support PRIVATE <gtest/gtest.h> <algorithm> <cmath>
  <filesystem> <fstream> <string> <vector>)
idv_target_defaults(idv_test_support)
# The suites and this library compile with -fPIC, as Qt's interface asks of the suites that link
# Qt: one setting for all, so every suite can use the one precompiled header (GCC refuses a
# header precompiled with other -fpic/-fpie settings).
set_target_properties(idv_test_support PROPERTIES POSITION_INDEPENDENT_CODE OFF)
target_compile_options(idv_test_support PRIVATE -fPIC)

# idv_add_gtest(<name> LABELS ... SOURCES ... DEPS ... [NOT_SANITIZED])
# NOT_SANITIZED: a unit or phantom suite the sanitizer stage does not build (CI time: the
# suite's Qt widget library or the `idv` program costs minutes to build instrumented, for code
# other sanitized suites already reach; the release stage runs it).
function(idv_add_gtest name)
  cmake_parse_arguments(ARG "NOT_SANITIZED" "" "LABELS;SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} idv_test_support GTest::gtest GTest::gtest_main)
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE OFF)
  target_compile_options(${name} PRIVATE -fPIC)
  target_precompile_headers(${name} REUSE_FROM idv_test_support)
  # GCC 12 reports its own std::string internals (-Warray-bounds, -Wstringop-overflow in
  # char_traits' memcpy under `literal + string`) once the standard headers come from a
  # precompiled header: its known middle-end false positives, not our code, and only in the
  # suites (libraries keep both warnings). The sanitizer stage checks bounds for real.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${name} PRIVATE -Wno-array-bounds -Wno-stringop-overflow)
  endif()
  target_compile_definitions(${name} PRIVATE
    IDV_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    IDV_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data"
    IDV_CLI="$<TARGET_FILE:idv>")
  idv_target_defaults(${name})
  # The sanitizer preset builds only the suites it runs (unit and phantom, not slow).
  if(("unit" IN_LIST ARG_LABELS OR "phantom" IN_LIST ARG_LABELS) AND NOT "slow" IN_LIST ARG_LABELS
     AND NOT ARG_NOT_SANITIZED)
    set_property(GLOBAL APPEND PROPERTY IDV_SANITIZER_SUITES ${name})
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

# `unit_phantom_tests`: every unit and phantom suite (what the asan preset builds and runs).
get_property(suites GLOBAL PROPERTY IDV_SANITIZER_SUITES)
add_custom_target(unit_phantom_tests)
add_dependencies(unit_phantom_tests ${suites})
