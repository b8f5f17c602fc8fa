#include "WorkstationWindow.h"

#include <QGridLayout>

namespace idv::workstation {

WorkstationWindow::WorkstationWindow(std::shared_ptr<const CtVolume> ct,
                                     std::shared_ptr<const LabelVolume> focus,
                                     importance::Scene scene, QWidget* parent)
    : QMainWindow(parent), cursor_(std::make_shared<views::SliceCursor>(ct->geometry())) {
  setWindowTitle("idv workstation");
  auto* central = new QWidget(this);
  auto* grid = new QGridLayout(central);
  grid->setSpacing(2);
  grid->setContentsMargins(2, 2, 2, 2);
  view3d_ = new views::View3D(central);
  const views::SliceOrientation order[3] = {views::SliceOrientation::Axial,
                                            views::SliceOrientation::Coronal,
                                            views::SliceOrientation::Sagittal};
  for (const views::SliceOrientation o : order) {
    auto* v = new views::SliceViewer(o, central);
    v->setVolume(ct, cursor_);
    if (focus) {
      v->setLabels(focus, 0.5);
    }
    slices_[static_cast<std::size_t>(o)] = v;
  }
  // 3D top left, axial top right, coronal bottom left, sagittal bottom right.
  grid->addWidget(view3d_, 0, 0);
  grid->addWidget(slices_[0], 0, 1);
  grid->addWidget(slices_[1], 1, 0);
  grid->addWidget(slices_[2], 1, 1);
  setCentralWidget(central);
  // One cursor: a view that moves it refreshes the other two.
  for (views::SliceViewer* from : slices_) {
    for (views::SliceViewer* to : slices_) {
      if (from != to) {
        connect(from, &views::SliceViewer::cursorMoved, to, &views::SliceViewer::refresh);
      }
    }
  }
  view3d_->setScene(std::move(scene));
}

}  // namespace idv::workstation
