# Helpers that give every idv target the same warnings and layout.

set(IDV_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align
    -Woverloaded-virtual -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)

# UBSan checks left out of the files that are mostly ITK template code (its registration,
# connected components, morphology and distance maps): vptr, alignment, null and
# pointer-overflow instrument ITK's own templates there, which doubled their compile under the
# sanitizers (breast/src/MotionCorrection.cpp alone: 84.7 s with every check, 38.0 s without
# these four, ASan only 41.0 s). ASan and UBSan's other checks (signed overflow, shifts, float
# casts, bounds, ...) stay on in those files; pointer-overflow was already off there, as ITK
# 5.2's neighbourhood iterators offset a null pointer while setting up
# (itkConstNeighborhoodIterator.hxx:705). Harmless without sanitizers.
set(IDV_ITK_UBSAN_TRIM "-fno-sanitize=vptr,alignment,null,pointer-overflow")

function(idv_target_defaults target)
  target_compile_options(${target} PRIVATE ${IDV_WARNINGS})
  if(IDV_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# idv_add_module(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Creates library idv_<name> with public headers in <module>/include.
function(idv_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(idv_${name} ${ARG_SOURCES})
  add_library(idv::${name} ALIAS idv_${name})
  target_include_directories(idv_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(idv_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  idv_target_defaults(idv_${name})
endfunction()
