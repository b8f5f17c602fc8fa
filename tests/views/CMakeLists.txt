idv_add_gtest(views_tests LABELS unit
  SOURCES SliceCursorTest.cpp SliceImageTest.cpp MeasureLinesTest.cpp
  DEPS idv_views_logic)
# Widgets offscreen (QtTestMain sets QT_QPA_PLATFORM=offscreen when no platform is given).
idv_add_gtest(views_widget_tests LABELS gui
  SOURCES SliceViewerTest.cpp ../support/QtTestMain.cpp
  DEPS idv_views Qt6::Test)
idv_add_gtest(view3d_tests LABELS gui
  SOURCES View3DTest.cpp ../support/QtTestMain.cpp
  DEPS idv_views idv_phantoms Qt6::Test)
idv_add_gtest(workstation_tests LABELS gui
  SOURCES WorkstationScreenshotTest.cpp
  DEPS Qt6::Gui)
add_dependencies(workstation_tests idv-workstation idv)
target_compile_definitions(workstation_tests PRIVATE IDV_WORKSTATION="$<TARGET_FILE:idv-workstation>")
