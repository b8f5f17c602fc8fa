idv_add_gtest(core_tests LABELS unit
  SOURCES GeometryTest.cpp VolumeTest.cpp VoxelBufferTest.cpp StagedPathTest.cpp RegionAxesTest.cpp
    MemoryPolicyTest.cpp
  DEPS idv_core)
idv_add_gtest(core_view_tests LABELS unit
  SOURCES ToolkitViewTest.cpp
  DEPS idv_core_itk idv_core_vtk)
idv_add_gtest(phantom_unit_tests LABELS unit
  SOURCES EffectsTest.cpp KineticsTest.cpp ShapesTest.cpp
  DEPS idv_phantoms idv_breast)
