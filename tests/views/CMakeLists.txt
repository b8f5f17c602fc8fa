idv_add_gtest(views_tests LABELS unit
  SOURCES SliceCursorTest.cpp SliceImageTest.cpp
  DEPS idv_views)
