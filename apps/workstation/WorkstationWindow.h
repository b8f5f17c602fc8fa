// The workstation's main window: the importance-driven 3D view and the axial, coronal and
// sagittal slice viewers in a 2x2 layout, all on one linked cursor. Thin: the views and the
// renderer do the work; this wires them.
#pragma once

#include <QMainWindow>
#include <array>
#include <memory>

#include "idv/core/LabelVolume.h"
#include "idv/importance/Scene.h"
#include "idv/views/SliceCursor.h"
#include "idv/views/SliceViewer.h"
#include "idv/views/View3D.h"

namespace idv::workstation {

class WorkstationWindow : public QMainWindow {
  Q_OBJECT

 public:
  WorkstationWindow(std::shared_ptr<const CtVolume> ct, std::shared_ptr<const LabelVolume> focus,
                    importance::Scene scene, QWidget* parent = nullptr);

  [[nodiscard]] views::View3D& view3d() { return *view3d_; }
  [[nodiscard]] views::SliceViewer& slice(views::SliceOrientation o) {
    return *slices_[static_cast<std::size_t>(o)];
  }
  [[nodiscard]] views::SliceCursor& cursor() { return *cursor_; }

 private:
  std::shared_ptr<views::SliceCursor> cursor_;
  views::View3D* view3d_ = nullptr;
  std::array<views::SliceViewer*, 3> slices_{};
};

}  // namespace idv::workstation
