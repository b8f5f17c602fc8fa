# views: the slice viewers and the 3D view of the workstation. This first part is Qt-free logic
# the widgets will paint (issue #7): the linked cursor model and the slice pictures (VTK
# reslicing, window/level, label overlays).
idv_add_module(views
  SOURCES src/SliceCursor.cpp src/SliceImage.cpp
  PUBLIC_DEPS idv_core
  PRIVATE_DEPS idv_core_vtk VTK::ImagingCore)
