// The rendering panel: compositing mode (DVR, MImP cylindrical / conical with its slope, AImC
// image / object space, VPImC local / global), levels-of-sparseness scheme, style of the
// context, halo, labels, shading and the context's transfer-function preset; folded away below
// them, the importances (focus, each context band), halo width and colour, the 3D view's quality
// (sample distance, and whether the frame shown is a preview) and the context style's
// parameters. Every change is emitted at once as the whole RenderSettings. Below, the slice
// viewers' window (CT presets, or the MR percentile window) and the overlays' opacity.
#pragma once

#include "idv/views/SliceImage.h"

#include <QWidget>
#include <vector>

#include "idv/importance/RenderPlan.h"
#include "idv/plugin/WorkstationScene.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QTableWidget;
class QSlider;

namespace idv::plugin {

class RenderingPanel : public QWidget {
  Q_OBJECT

 public:
  explicit RenderingPanel(QWidget* parent = nullptr);

  [[nodiscard]] RenderSettings settings() const;
  /// Shows `s` without emitting.
  void setSettings(const RenderSettings& s);
  /// The context presets offered (file names in resources/tf without .json).
  void setPresets(const QStringList& presets);
  /// Offers the CT window presets (CT) or only the percentile window (MR).
  void setModality(const QString& modality);
  /// The last global VPImC balance (residual, renders, warm or cold); empty hides it.
  void setBalanceStatus(const QString& text);
  /// The 3D view's frame shown: 1 full quality, > 1 a preview at that fraction of the size.
  void setFrameQuality(int downsample);
  /// Each object's share of the visibility in the current view against its share of the
  /// importance (thesis Sec. 5.1), one table row per object.
  void setVisibility(const std::vector<importance::ObjectVisibility>& objects);

 signals:
  void settingsChanged(const idv::plugin::RenderSettings& settings);
  /// Index into views::ctWindowPresets(), or -1 for the percentile window (MR).
  void sliceWindowChanged(int preset);
  /// Opacity in [0, 1] of the mask (or findings' regions) and of the probability overlay.
  void overlayChanged(double mask, double probability);
  /// The slice viewers' slab: on or off, thickness (mm) and mode (key S in a viewer toggles it).
  void slabChanged(bool on, const idv::views::Slab& slab);
  /// The reader asks for the visibility of each object in the current view.
  void visibilityRequested();

 private:
  void emitChange();

  QCheckBox* slabOn_ = nullptr;
  QDoubleSpinBox* slabMm_ = nullptr;
  QComboBox* slabMode_ = nullptr;
  QComboBox* mode_ = nullptr;
  QLabel* balanceStatus_ = nullptr;
  QWidget* detail_ = nullptr;
  QDoubleSpinBox* focusImportance_ = nullptr;
  QDoubleSpinBox* bandImportance_[3] = {nullptr, nullptr, nullptr};
  QDoubleSpinBox* contextImportance_ = nullptr;
  QDoubleSpinBox* haloWidth_ = nullptr;
  QComboBox* haloColour_ = nullptr;
  QDoubleSpinBox* sampleDistance_ = nullptr;
  QLabel* frameQuality_ = nullptr;
  QDoubleSpinBox* contour_[3] = {nullptr, nullptr, nullptr};
  QDoubleSpinBox* localMipThreshold_ = nullptr;
  QTableWidget* visibility_ = nullptr;
  QDoubleSpinBox* slope_ = nullptr;
  QComboBox* sparseness_ = nullptr;
  QComboBox* style_ = nullptr;
  QCheckBox* halo_ = nullptr;
  QCheckBox* labels_ = nullptr;
  QCheckBox* shaded_ = nullptr;
  QComboBox* preset_ = nullptr;
  QComboBox* window_ = nullptr;
  QSlider* maskOpacity_ = nullptr;
  QSlider* probabilityOpacity_ = nullptr;
  bool quiet_ = false;
};

}  // namespace idv::plugin
