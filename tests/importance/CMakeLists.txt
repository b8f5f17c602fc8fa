idv_add_gtest(importance_tests LABELS unit
  SOURCES CompositingTest.cpp RendererTest.cpp ImportanceCompositingTest.cpp SceneJsonTest.cpp
    FindingImportanceTest.cpp VisibilityTest.cpp PickTest.cpp NumericalHardCasesTest.cpp
    RayKernelTest.cpp GradientBricksTest.cpp KernelEquivalenceTest.cpp ThesisFidelityTest.cpp
    LabelLayoutTest.cpp BlockStatsTest.cpp CutoutSmoothingTest.cpp
  DEPS idv_importance idv_phantoms)
# The eigen-solver and blob measures are header-only: the hard-cases suite needs no ITK.
target_include_directories(importance_tests PRIVATE ${PROJECT_SOURCE_DIR}/detection/include)
idv_add_gtest(golden_image_tests LABELS phantom
  SOURCES GoldenImageTest.cpp ../support/GoldenImage.cpp
  DEPS idv_importance idv_phantoms)
