idv_add_gtest(breast_unit_tests LABELS unit
  SOURCES LesionsTest.cpp DceImagesTest.cpp SurfaceExportTest.cpp
    ../support/ProneBreast.cpp
  DEPS idv_breast)
# The numbers of #20 on phantoms with noise, partial volume and motion: registration of five
# phases per seed, so slow (and not built instrumented).
idv_add_gtest(breast_phantom_tests LABELS phantom slow
  SOURCES DceAnalysisPhantomTest.cpp
  DEPS idv_breast idv_phantoms)
