#include "idv/plugin/ImportanceWorkspace.h"

#include <algorithm>

#include <QEvent>
#include <QGridLayout>

namespace idv::plugin {

ImportanceWorkspace::ImportanceWorkspace(std::filesystem::path resources, QWidget* parent)
    : QWidget(parent), resources_(std::move(resources)) {
  setObjectName("importanceWorkspace");
  grid_ = new QGridLayout(this);
  grid_->setSpacing(2);
  grid_->setContentsMargins(0, 0, 0, 0);
  view3d_ = new views::View3D(this);
  view3d_->setObjectName("view3d");
  view3d_->installEventFilter(this);
  const std::array<views::SliceOrientation, 3> order = {views::SliceOrientation::Axial,
                                                        views::SliceOrientation::Coronal,
                                                        views::SliceOrientation::Sagittal};
  const std::array<const char*, 3> names = {"axialView", "coronalView", "sagittalView"};
  for (std::size_t n = 0; n < 3; ++n) {
    auto* v = new views::SliceViewer(order[n], this);
    v->setObjectName(names[n]);
    v->installEventFilter(this);
    slices_[n] = v;
    connect(v, &views::SliceViewer::cursorMoved, this, [this, v] {
      for (views::SliceViewer* other : slices_) {
        if (other != v) {
          other->refresh();
        }
      }
      if (cursor_) {
        view3d_->setMarker(cursor_->position());
      }
      emit cursorMovedHere();
    });
    connect(v, &views::SliceViewer::addNoduleRequested, this,
            [this] { emit addNoduleRequested(cursor_ ? cursor_->position() : Vec3{}); });
  }
  connect(view3d_, &views::View3D::markRequested, this, [this](double x, double y, double z) {
    emit addNoduleRequested(Vec3{x, y, z});
  });
  connect(view3d_, &views::View3D::picked, this, [this](double x, double y, double z, int) {
    moveCursorTo(Vec3{x, y, z});
    emit cursorMovedHere();
  });
  layoutViews();
}

void ImportanceWorkspace::layoutViews() {
  // 3D top left, axial top right, coronal bottom left, sagittal bottom right.
  const std::array<QWidget*, 4> views = {view3d_, slices_[0], slices_[1], slices_[2]};
  for (QWidget* w : views) {
    grid_->removeWidget(w);
    w->setVisible(maximised_ == nullptr || maximised_ == w);
  }
  if (maximised_ != nullptr) {
    grid_->addWidget(maximised_, 0, 0, 2, 2);
    return;
  }
  grid_->addWidget(view3d_, 0, 0);
  grid_->addWidget(slices_[0], 0, 1);
  grid_->addWidget(slices_[1], 1, 0);
  grid_->addWidget(slices_[2], 1, 1);
}

void ImportanceWorkspace::toggleMaximised(QWidget* view) {
  maximised_ = maximised_ == view ? nullptr : view;
  layoutViews();
}

bool ImportanceWorkspace::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() == QEvent::MouseButtonDblClick) {
    toggleMaximised(qobject_cast<QWidget*>(watched));
    return true;
  }
  return QWidget::eventFilter(watched, event);
}

void ImportanceWorkspace::setDataset(std::shared_ptr<const Dataset> dataset,
                                     std::shared_ptr<views::SliceCursor> cursor) {
  dataset_ = std::move(dataset);
  cursor_ = std::move(cursor);
  findings_.clear();
  regions_.reset();
  probability_.reset();
  focus_.clear();
  phase_ = dataset_ && dataset_->isDce() ? 1 : 0;  // DCE: the first post-contrast phase
  sliceImage_.reset();
  sliceLabels_.reset();
  dceContext_ = DceContext{};
  maskFocus_ = dataset_ && dataset_->mask != nullptr;
  scene_.reset();
  if (!dataset_) {
    return;
  }
  const bool ct = dataset_->modality == "CT";
  for (views::SliceViewer* v : slices_) {
    v->setVolume(dataset_->phases[phase_], cursor_);
    v->setLabels(dataset_->mask, maskOpacity_);
    v->setProbability(nullptr);
  }
  setSliceWindow(ct ? 0 : -1);  // CT: Lung; MR: from the phase's percentiles
  view3d_->setMarker(cursor_->position());
  rebuild();
}

void ImportanceWorkspace::setFindings(std::vector<Finding> findings,
                                      std::shared_ptr<const LabelVolume> regions,
                                      std::shared_ptr<const FloatVolume> probability) {
  findings_ = std::move(findings);
  regions_ = std::move(regions);
  probability_ = std::move(probability);
  focus_.clear();
  rejected_.clear();
  for (views::SliceViewer* v : slices_) {
    if (regions_ && !dataset_->mask) {
      v->setLabels(regions_, maskOpacity_);
    }
    v->setProbability(probability_, probabilityOpacity_);
  }
  rebuild();
}

void ImportanceWorkspace::setFocusFindings(const std::vector<int>& indices) {
  focus_.clear();
  for (const int i : validFindingIndices(indices, findings_.size())) {
    if (std::find(rejected_.begin(), rejected_.end(), i) == rejected_.end()) {
      focus_.push_back(i);
    }
  }
  rebuild();
}

void ImportanceWorkspace::setSlab(bool on, const views::Slab& slab) {
  for (views::SliceViewer* v : slices_) {
    v->setSlab(slab);
    v->setSlabOn(on);
  }
}

void ImportanceWorkspace::setRejectedFindings(std::vector<int> indices) {
  rejected_ = std::move(indices);
}

void ImportanceWorkspace::setMaskFocus(bool on) {
  maskFocus_ = on;
  rebuild();
}

void ImportanceWorkspace::setSettings(const RenderSettings& settings) {
  settings_ = settings;
  rebuild();
}

void ImportanceWorkspace::setPhases(std::vector<std::shared_ptr<const CtVolume>> phases) {
  if (!dataset_ || phases.size() != dataset_->phases.size() ||
      !std::all_of(phases.begin(), phases.end(), [&](const auto& p) {
        return p && p->geometry().sameGrid(dataset_->geometry());
      })) {
    return;
  }
  auto d = std::make_shared<Dataset>(*dataset_);
  d->phases = std::move(phases);
  dataset_ = std::move(d);
  if (!sliceImage_) {
    for (views::SliceViewer* v : slices_) {
      v->setVolume(dataset_->phases[phase_], cursor_);
    }
  }
  rebuild();
}

void ImportanceWorkspace::setDceContext(DceContext context) {
  dceContext_ = std::move(context);
  rebuild();
}

void ImportanceWorkspace::setPhase(std::size_t phase) {
  if (!dataset_ || phase >= dataset_->phases.size() || phase == phase_) {
    return;
  }
  phase_ = phase;
  if (!sliceImage_) {
    for (views::SliceViewer* v : slices_) {
      v->setVolume(dataset_->phases[phase_], cursor_);
    }
  }
  rebuild();
}

void ImportanceWorkspace::setSliceImage(std::shared_ptr<const CtVolume> volume) {
  if (!dataset_ || (volume && !volume->geometry().sameGrid(dataset_->geometry()))) {
    return;
  }
  sliceImage_ = std::move(volume);
  for (views::SliceViewer* v : slices_) {
    v->setVolume(sliceImage_ ? sliceImage_ : dataset_->phases[phase_], cursor_);
  }
  setSliceWindow(-1);
}

void ImportanceWorkspace::setSliceLabels(std::shared_ptr<const LabelVolume> labels) {
  if (!dataset_ || (labels && !labels->geometry().sameGrid(dataset_->geometry()))) {
    return;
  }
  sliceLabels_ = std::move(labels);
  setOverlayOpacity(maskOpacity_, probabilityOpacity_);
}

void ImportanceWorkspace::setOverlayOpacity(double mask_opacity, double probability_opacity) {
  maskOpacity_ = mask_opacity;
  probabilityOpacity_ = probability_opacity;
  for (views::SliceViewer* v : slices_) {
    v->setLabels(sliceLabels_                 ? sliceLabels_
                 : dataset_ && dataset_->mask ? dataset_->mask
                                              : regions_,
                 maskOpacity_);
    v->setProbability(probability_, probabilityOpacity_);
  }
}

void ImportanceWorkspace::setSliceWindow(int preset) {
  if (!dataset_) {
    return;
  }
  views::WindowLevel w;
  const auto presets = views::ctWindowPresets();
  if (preset >= 0 && static_cast<std::size_t>(preset) < presets.size()) {
    w = presets[static_cast<std::size_t>(preset)];
  } else {
    // Scanner units (MR) have no fixed presets: the shown image's 1st-99th percentiles.
    const CtVolume& shown = sliceImage_ ? *sliceImage_ : *dataset_->phases[phase_];
    Volume<float> f(shown.geometry());
    std::copy(shown.voxels().begin(), shown.voxels().end(), f.voxels().begin());
    w = views::percentileWindow(f);
  }
  for (views::SliceViewer* v : slices_) {
    v->setWindow(w);
  }
}

void ImportanceWorkspace::cursorChanged() {
  for (views::SliceViewer* v : slices_) {
    v->refresh();
  }
  if (cursor_) {
    view3d_->setMarker(cursor_->position());
  }
}

void ImportanceWorkspace::moveCursorTo(const Vec3& lps) {
  if (!cursor_) {
    return;
  }
  cursor_->setPosition(lps);
  cursorChanged();
}

void ImportanceWorkspace::showScene(importance::Scene scene) {
  scene_ = scene;
  view3d_->setScene(std::move(scene));
}

void ImportanceWorkspace::rebuild() {
  if (!dataset_) {
    return;
  }
  FocusChoice focus;
  focus.findings = selectFindings(findings_, focus_);
  focus.regions = regions_.get();
  focus.mask = maskFocus_ && focus.findings.empty();
  const importance::Camera camera = scene_ ? view3d_->camera() : defaultCamera(*dataset_, 512, 512);
  try {
    showScene(buildWorkstationScene(*dataset_, phase_, settings_, focus, resources_, camera,
                                    &dceContext_));
    emit sceneChanged();
  } catch (const std::exception& e) {
    emit sceneFailed(QString::fromUtf8(e.what()));
  }
}

}  // namespace idv::plugin
