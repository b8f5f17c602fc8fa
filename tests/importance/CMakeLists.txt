idv_add_gtest(importance_tests LABELS unit
  SOURCES CompositingTest.cpp RendererTest.cpp ImportanceCompositingTest.cpp SceneJsonTest.cpp
    FindingImportanceTest.cpp VisibilityTest.cpp PickTest.cpp
  DEPS idv_importance idv_phantoms)
idv_add_gtest(golden_image_tests LABELS phantom
  SOURCES GoldenImageTest.cpp
  DEPS idv_importance idv_phantoms)
