# The workstation's plugin layer: the importance plugin's logic (unit), the host's plugin
# discovery and job runner with deliberately bad plugins, and the plugin in the real host
# window (gui, offscreen).
idv_add_gtest(plugin_logic_tests LABELS unit NOT_SANITIZED
  SOURCES WorkstationSceneTest.cpp TumourAnalysisTest.cpp
  DEPS idv_importance_plugin_ui idv_phantoms)

set(IDV_BAD_PLUGIN_DIR ${CMAKE_BINARY_DIR}/tests/bad-plugins)
foreach(bad wrong-iid wrong-version needs-more)
  string(REPLACE "-" ";" parts ${bad})
  set(src "")
  foreach(p ${parts})
    string(SUBSTRING ${p} 0 1 first)
    string(TOUPPER ${first} first)
    string(SUBSTRING ${p} 1 -1 rest)
    string(APPEND src "${first}${rest}")
  endforeach()
  idv_add_plugin(idv-test-${bad} SOURCES bad/${src}Plugin.cpp DEPS idv_plugin_api
    OUTPUT_DIR ${IDV_BAD_PLUGIN_DIR})
endforeach()

idv_add_gtest(plugin_host_tests LABELS gui
  SOURCES PluginHostTest.cpp HostWindowTest.cpp PacsDialogTest.cpp ../support/QtTestMain.cpp
  DEPS idv_plugin_host idv_test_dicom_fixtures Qt6::Test)
add_dependencies(plugin_host_tests idv idv-importance idv-slices idv-test-wrong-iid
  idv-test-wrong-version idv-test-needs-more)
target_compile_definitions(plugin_host_tests PRIVATE IDV_PLUGIN_DIR="${IDV_PLUGIN_DIR}"
  IDV_BAD_PLUGIN_DIR="${IDV_BAD_PLUGIN_DIR}")

idv_add_gtest(importance_plugin_tests LABELS gui
  SOURCES ImportancePluginTest.cpp ../support/QtTestMain.cpp
  DEPS idv_importance_plugin_ui idv_plugin_host idv_phantoms idv_reading Qt6::Test)

# It reads the built programs' imports and folder permissions: nothing a sanitizer would watch,
# and under ASan it would build the whole Qt workstation and its plugins instrumented.
idv_add_gtest(security_tests LABELS unit NOT_SANITIZED
  SOURCES NoNetworkTest.cpp
  DEPS idv_core)
add_dependencies(security_tests idv idv-workstation idv-importance idv-slices)
target_compile_definitions(security_tests PRIVATE IDV_PLUGIN_DIR="${IDV_PLUGIN_DIR}"
  IDV_WORKSTATION="$<TARGET_FILE:idv-workstation>" IDV_BUILD_DIR="${CMAKE_BINARY_DIR}")
