# GoogleTest suites. Labels: unit, phantom, gui, realdata, slow (ctest -L <label>).
include(GoogleTest)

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
