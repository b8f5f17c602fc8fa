# views: the workstation's slice viewers and 3D view (Qt6 widgets, idv_views) and the Qt-free
# logic they paint (idv_views_logic): the linked cursor model and the slice pictures (VTK
# reslicing, window/level, label overlays), which the CLI's demo also writes as PNG. Tests drive
# the logic directly and the widgets offscreen.
idv_add_module(views_logic
  SOURCES src/SliceCursor.cpp src/SliceImage.cpp src/MeasureLines.cpp
  PUBLIC_DEPS idv_core
  PRIVATE_DEPS idv_core_vtk VTK::ImagingCore)
idv_add_module(views
  SOURCES src/SliceViewer.cpp src/View3D.cpp
    include/idv/views/SliceViewer.h include/idv/views/View3D.h
  PUBLIC_DEPS idv_views_logic idv_importance Qt6::Widgets)
set_target_properties(idv_views PROPERTIES AUTOMOC ON)
# The slab loop (SliceImage.cpp) is a max/min/sum over rows of voxels: -O3 vectorises it.
set_source_files_properties(src/SliceImage.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:RelWithDebInfo,Release>:-O3>")
