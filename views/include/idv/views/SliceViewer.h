// A slice viewer widget (Qt6): paints the volume resliced on its plane through the shared
// linked cursor, with orientation labels, the slice position, a scale bar and an optional label
// overlay. Keys 1-4 choose the CT window presets (Lung, Mediastinum, Bone, Soft tissue).
// Wheel or Page Up/Down scroll slices, Ctrl+wheel zooms, a left click or drag moves
// the cursor, a right drag changes window/level, a middle drag pans, Shift+click asks to add a
// nodule there. A probability volume can be overlaid in heat colours, and measurement lines (a
// nodule's axes) drawn on the slice they lie in, their endpoints dragged to edit them. The
// logic it shows lives in SliceCursor, SliceImage and MeasureLines; the widget only maps events
// and paints.
#pragma once

#include <QImage>
#include <QPointF>
#include <QWidget>
#include <memory>
#include <optional>
#include <vector>

#include "idv/core/LabelVolume.h"
#include "idv/core/Volume.h"
#include "idv/views/MeasureLines.h"
#include "idv/views/SliceCursor.h"
#include "idv/views/SliceImage.h"

class QPainter;

namespace idv::views {

class SliceViewer : public QWidget {
  Q_OBJECT

 public:
  explicit SliceViewer(SliceOrientation orientation, QWidget* parent = nullptr);

  /// The volume (HU) and the cursor shared with the other views.
  void setVolume(std::shared_ptr<const CtVolume> volume, std::shared_ptr<SliceCursor> cursor);
  void setLabels(std::shared_ptr<const LabelVolume> labels, double opacity = 0.4);
  /// A probability overlay in [0, 1] (e.g. nodule probability), drawn in heat colours above
  /// `threshold` with `opacity` x probability; null removes it.
  void setProbability(std::shared_ptr<const FloatVolume> probability, double opacity = 0.5,
                      double threshold = 0.1);
  [[nodiscard]] double labelOpacity() const { return labelOpacity_; }
  [[nodiscard]] const std::shared_ptr<const CtVolume>& volume() const { return volume_; }
  [[nodiscard]] const std::shared_ptr<const LabelVolume>& labels() const { return labels_; }
  void setWindow(const WindowLevel& window);
  [[nodiscard]] const WindowLevel& window() const { return window_; }
  /// The slab the view shows when slabs are on (default 10 mm MIP, how lungs are searched for
  /// nodules), and whether they are on (key S toggles).
  void setSlab(const Slab& slab);
  void setSlabOn(bool on);
  [[nodiscard]] const Slab& slab() const { return slab_; }
  [[nodiscard]] bool slabOn() const { return slabOn_; }
  /// Lines drawn on the slice they lie in (within half a slice step); their endpoints can be
  /// dragged (measureLineEdited when released).
  void setMeasureLines(std::vector<MeasureLine> lines);
  [[nodiscard]] const std::vector<MeasureLine>& measureLines() const { return lines_; }
  /// The lines the current slice shows (indices into measureLines()).
  [[nodiscard]] std::vector<std::size_t> visibleMeasureLines() const;
  [[nodiscard]] const SliceFrame& frame() const { return frame_; }
  [[nodiscard]] SliceOrientation orientation() const { return orientation_; }
  [[nodiscard]] double zoom() const { return zoom_; }
  /// The slice picture last built (before scaling to the widget), RGB.
  [[nodiscard]] const QImage& sliceImage() const { return image_; }
  /// Widget position -> slice picture pixel (u, v), and back.
  [[nodiscard]] QPointF widgetToSlice(const QPointF& p) const;
  [[nodiscard]] QPointF sliceToWidget(const QPointF& uv) const;

 signals:
  /// The cursor moved from this view (click, drag or scroll): the other views refresh.
  void cursorMoved();
  /// Shift+click: the cursor moved to the click, which asks to add a nodule there.
  void addNoduleRequested();
  /// The reader dragged an endpoint of measure line `index` and let go (measureLines() holds
  /// the new endpoints).
  void measureLineEdited(int index);

 public slots:
  /// Rebuilds the picture (the cursor or the data changed elsewhere).
  void refresh();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  [[nodiscard]] double scale() const;
  [[nodiscard]] QPointF offset() const;
  void scroll(int steps);
  [[nodiscard]] double planeToleranceMm() const;
  void paintMeasureLines(QPainter& p) const;

  SliceOrientation orientation_;
  std::shared_ptr<const CtVolume> volume_;
  std::shared_ptr<const LabelVolume> labels_;
  std::shared_ptr<const FloatVolume> probability_;
  double probabilityOpacity_ = 0.5;
  double probabilityThreshold_ = 0.1;
  std::shared_ptr<SliceCursor> cursor_;
  SliceFrame frame_;
  WindowLevel window_{"Lung", -600.0, 1500.0};
  Slab slab_{10.0, SlabMode::Mip};
  bool slabOn_ = false;
  double labelOpacity_ = 0.4;
  QImage image_;
  double zoom_ = 1.0;
  QPointF pan_{0.0, 0.0};
  QPointF lastMouse_;
  std::vector<MeasureLine> lines_;
  std::optional<EndpointHit> dragging_;
};

}  // namespace idv::views
