cmake_minimum_required(VERSION 3.25)
# ITK's CMake config needs the C language enabled.
project(idv VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The workstation's plugins are shared modules that link the static idv libraries.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(IDV_WERROR "Treat warnings as errors in idv's own targets" OFF)
option(IDV_BUILD_TESTS "Build the GoogleTest suites" ON)
option(IDV_BUILD_BENCH "Build the benchmarks" ON)
option(IDV_BUILD_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# LLVM's lld links the tests, plugins and programs in a fraction of GNU ld's time (measured in
# docs/architecture.md, "Build time"); GNU ld where lld is missing.
option(IDV_USE_LLD "Link with lld when the compiler accepts -fuse-ld=lld" ON)
if(IDV_USE_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld IDV_HAVE_LLD)
  if(IDV_HAVE_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(IdvTargets)
include(IdvDependencies)

# Modules, lowest first: dependencies point down only (see docs/architecture.md).
add_subdirectory(core)
add_subdirectory(dicom)
foreach(dir phantoms detection breast reading importance views report plugin apps)
  if(EXISTS ${CMAKE_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(IDV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
include(IdvInstall)

if(IDV_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

if(IDV_BUILD_TESTS)
  enable_testing()
  if(EXISTS ${CMAKE_SOURCE_DIR}/tests/CMakeLists.txt)
    add_subdirectory(tests)
  endif()
endif()
