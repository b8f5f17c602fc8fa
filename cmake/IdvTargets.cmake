# Helpers that give every idv target the same warnings and layout.

set(IDV_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align
    -Woverloaded-virtual -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)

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
