# views: the workstation's slice viewers and 3D view (Qt6 widgets) and the Qt-free logic they
# paint: the linked cursor model and the slice pictures (VTK reslicing, window/level, label
# overlays). Tests drive the logic directly and the widgets offscreen.
idv_add_module(views
  SOURCES src/SliceCursor.cpp src/SliceImage.cpp src/SliceViewer.cpp src/View3D.cpp
    include/idv/views/SliceViewer.h include/idv/views/View3D.h
  PUBLIC_DEPS idv_core idv_importance Qt6::Widgets
  PRIVATE_DEPS idv_core_vtk VTK::ImagingCore)
set_target_properties(idv_views PROPERTIES AUTOMOC ON)
