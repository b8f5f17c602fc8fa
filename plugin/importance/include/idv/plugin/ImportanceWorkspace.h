// The importance-driven plugin's main view: the 3D importance-driven view (top left) and the
// axial, coronal and sagittal slice viewers, on the host's shared cursor. It owns what the 3D
// view shows -- the phase, the focus (selected findings or the mask) and the render settings --
// and rebuilds the scene (WorkstationScene.h) when one changes, keeping the camera. A
// double-click on a view maximises it (again: back to 2x2). A click in the 3D view picks and
// moves the cursor there; Shift+click in any view asks to add a nodule at that point.
#pragma once

#include <QWidget>
#include <array>
#include <filesystem>
#include <memory>
#include <optional>

#include "idv/plugin/Dataset.h"
#include "idv/plugin/WorkstationScene.h"
#include "idv/views/SliceViewer.h"
#include "idv/views/View3D.h"

class QGridLayout;

namespace idv::plugin {

class ImportanceWorkspace : public QWidget {
  Q_OBJECT

 public:
  explicit ImportanceWorkspace(std::filesystem::path resources, QWidget* parent = nullptr);

  void setDataset(std::shared_ptr<const Dataset> dataset,
                  std::shared_ptr<views::SliceCursor> cursor);
  /// Findings (CT detection) with their regions and probability volume (both optional).
  void setFindings(std::vector<Finding> findings, std::shared_ptr<const LabelVolume> regions,
                   std::shared_ptr<const FloatVolume> probability);
  /// The findings (indices into the findings) that are the focus; empty: none.
  void setFocusFindings(const std::vector<int>& indices);
  /// The slab of every slice viewer.
  void setSlab(bool on, const views::Slab& slab);
  /// Findings the reader rejected: never the focus of the 3D view, even when selected (applies
  /// from the next setFocusFindings).
  void setRejectedFindings(std::vector<int> indices);
  /// The dataset's mask as focus (MR tumour).
  void setMaskFocus(bool on);
  void setSettings(const RenderSettings& settings);
  /// A breast DCE study's 3D context (WorkstationScene.h); the phase until set.
  void setDceContext(DceContext context);
  void setPhase(std::size_t phase);
  /// Shows `phases` (a DCE study's motion-corrected phases: as many as the dataset's, on its
  /// grid; otherwise ignored) instead of the acquired ones, in the slice viewers and the 3D view.
  void setPhases(std::vector<std::shared_ptr<const CtVolume>> phases);
  /// The slice viewers show `volume` instead of the current phase (a DCE subtraction; null: the
  /// phase again), windowed on its own percentiles; the 3D view keeps the phase.
  void setSliceImage(std::shared_ptr<const CtVolume> volume);
  /// The slice viewers' label overlay becomes `labels` (the kinetic map; null: the mask or the
  /// findings again).
  void setSliceLabels(std::shared_ptr<const LabelVolume> labels);
  void setOverlayOpacity(double mask_opacity, double probability_opacity);
  /// The slice viewers' window: a CT preset (index into views::ctWindowPresets()) or, for -1,
  /// the current phase's 1st-99th percentile window.
  void setSliceWindow(int preset);
  /// The cursor moved elsewhere: slices and the 3D marker follow.
  void cursorChanged();
  /// Moves the cursor to `lps` (mm) and refreshes every view.
  void moveCursorTo(const Vec3& lps);

  /// The scene the 3D view shows (after the last change), for best view and VPImC jobs.
  [[nodiscard]] const std::optional<importance::Scene>& scene() const { return scene_; }
  /// Replaces the 3D view's scene as is (e.g. with balanced opacity scales).
  void showScene(importance::Scene scene);
  [[nodiscard]] const RenderSettings& settings() const { return settings_; }
  [[nodiscard]] const DceContext& dceContext() const { return dceContext_; }
  [[nodiscard]] const std::vector<Finding>& findings() const { return findings_; }
  [[nodiscard]] const std::vector<int>& focusFindings() const { return focus_; }
  [[nodiscard]] std::size_t phase() const { return phase_; }
  [[nodiscard]] const std::shared_ptr<const Dataset>& dataset() const { return dataset_; }

  [[nodiscard]] views::View3D& view3d() { return *view3d_; }
  [[nodiscard]] const views::View3D& view3d() const { return *view3d_; }
  [[nodiscard]] views::SliceViewer& slice(views::SliceOrientation o) {
    return *slices_[static_cast<std::size_t>(o)];
  }
  /// The maximised view, or null in the 2x2 layout.
  [[nodiscard]] QWidget* maximised() const { return maximised_; }
  void toggleMaximised(QWidget* view);

 signals:
  /// The cursor moved from one of these views (the host tells the other plugins).
  void cursorMovedHere();
  /// Shift+click in a slice viewer or the 3D view: the reader marks a nodule at `lps` (mm).
  void addNoduleRequested(const idv::Vec3& lps);
  /// The scene was rebuilt (compositing, focus, phase or settings changed).
  void sceneChanged();
  void sceneFailed(const QString& message);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  std::vector<int> rejected_;
  void rebuild();
  void layoutViews();

  std::filesystem::path resources_;
  std::shared_ptr<const Dataset> dataset_;
  std::shared_ptr<views::SliceCursor> cursor_;
  std::vector<Finding> findings_;
  std::shared_ptr<const LabelVolume> regions_;
  std::shared_ptr<const FloatVolume> probability_;
  std::vector<int> focus_;
  bool maskFocus_ = false;
  RenderSettings settings_;
  DceContext dceContext_;
  std::size_t phase_ = 0;
  std::shared_ptr<const CtVolume> sliceImage_;      ///< shown instead of the phase when set
  std::shared_ptr<const LabelVolume> sliceLabels_;  ///< overlay instead of mask/regions when set
  std::optional<importance::Scene> scene_;
  double maskOpacity_ = 0.4;
  double probabilityOpacity_ = 0.5;

  QGridLayout* grid_ = nullptr;
  views::View3D* view3d_ = nullptr;
  std::array<views::SliceViewer*, 3> slices_{};
  QWidget* maximised_ = nullptr;
};

}  // namespace idv::plugin
