# plugin: the contract between the workstation host and its plugins (api/), the host's side of
# it (host/: plugin discovery and checks, the job runner, the main window, dataset sources), the
# importance-driven plugin (importance/) and a minimal plain-slices plugin (slices/).
# Plugins are shared modules in <build>/lib/idv/plugins, the folder the host looks in.
set(IDV_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib/idv/plugins CACHE INTERNAL "")

add_library(idv_plugin_api INTERFACE)
target_include_directories(idv_plugin_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/api/include)
target_link_libraries(idv_plugin_api INTERFACE idv_core idv_dicom idv_views Qt6::Widgets)

add_library(idv_plugin_host STATIC
  host/src/PluginRegistry.cpp host/src/JobRunner.cpp host/src/HostWindow.cpp
  host/src/DatasetSources.cpp host/src/PacsDialog.cpp
  host/include/idv/plugin/JobRunner.h host/include/idv/plugin/HostWindow.h
  host/include/idv/plugin/PacsDialog.h)
target_include_directories(idv_plugin_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/host/include)
target_link_libraries(idv_plugin_host PUBLIC idv_plugin_api idv_dicom idv_dicom_net idv_phantoms
  idv_breast)
set_target_properties(idv_plugin_host PROPERTIES AUTOMOC ON)
idv_target_defaults(idv_plugin_host)

# The importance-driven plugin's logic and widgets (tests link this directly) ...
add_library(idv_importance_plugin_ui STATIC
  importance/src/WorkstationScene.cpp importance/src/TumourAnalysis.cpp
  importance/src/FindingsModel.cpp
  importance/src/FindingsPanel.cpp importance/src/RenderingPanel.cpp
  importance/src/DcePanel.cpp importance/src/LesionsPanel.cpp importance/src/ImportanceWorkspace.cpp
  importance/src/ImportancePlugin.cpp importance/src/ImportancePluginDce.cpp
  importance/src/ImportancePluginReading.cpp
  importance/include/idv/plugin/FindingsModel.h importance/include/idv/plugin/FindingsPanel.h
  importance/include/idv/plugin/RenderingPanel.h importance/include/idv/plugin/DcePanel.h
  importance/include/idv/plugin/LesionsPanel.h
  importance/include/idv/plugin/ImportanceWorkspace.h
  importance/include/idv/plugin/ImportancePlugin.h)
target_include_directories(idv_importance_plugin_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/importance/include)
target_link_libraries(idv_importance_plugin_ui
  PUBLIC idv_plugin_api idv_views idv_importance idv_reading idv_breast Qt6::Charts
  PRIVATE idv_report idv_detection idv_phantoms)
set_target_properties(idv_importance_plugin_ui PROPERTIES AUTOMOC ON)
idv_target_defaults(idv_importance_plugin_ui)

# idv_add_plugin(<target> SOURCES ... DEPS ... [OUTPUT_DIR dir]): a Qt plugin module that keeps
# the static idv libraries it links to itself (--exclude-libs), so plugins never interpose.
function(idv_add_plugin target)
  cmake_parse_arguments(ARG "" "OUTPUT_DIR" "SOURCES;DEPS" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS})
  target_link_options(${target} PRIVATE -Wl,--exclude-libs,ALL)
  if(NOT ARG_OUTPUT_DIR)
    set(ARG_OUTPUT_DIR ${IDV_PLUGIN_DIR})
  endif()
  set_target_properties(${target} PROPERTIES AUTOMOC ON PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIR})
  idv_target_defaults(${target})
endfunction()

# ... and the modules the host loads.
idv_add_plugin(idv-importance SOURCES importance/module/ImportancePluginModule.cpp
  DEPS idv_importance_plugin_ui)
idv_add_plugin(idv-slices SOURCES slices/SlicesPlugin.cpp DEPS idv_plugin_api)
