# views: the slice viewers and the 3D view of the workstation. This first part is the linked
# cursor model, free of Qt so tests drive it; the Qt6 widgets build on it (issue #7).
idv_add_module(views
  SOURCES src/SliceCursor.cpp
  PUBLIC_DEPS idv_core)
