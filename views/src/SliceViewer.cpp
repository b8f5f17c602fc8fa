#include "idv/views/SliceViewer.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace idv::views {

SliceViewer::SliceViewer(SliceOrientation orientation, QWidget* parent)
    : QWidget(parent), orientation_(orientation) {
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(false);
  setMinimumSize(128, 128);
}

void SliceViewer::setVolume(std::shared_ptr<const CtVolume> volume,
                            std::shared_ptr<SliceCursor> cursor) {
  volume_ = std::move(volume);
  cursor_ = std::move(cursor);
  refresh();
}

void SliceViewer::setLabels(std::shared_ptr<const LabelVolume> labels, double opacity) {
  labels_ = std::move(labels);
  labelOpacity_ = std::clamp(opacity, 0.0, 1.0);
  refresh();
}

void SliceViewer::setProbability(std::shared_ptr<const FloatVolume> probability, double opacity,
                                 double threshold) {
  probability_ = std::move(probability);
  probabilityOpacity_ = std::clamp(opacity, 0.0, 1.0);
  probabilityThreshold_ = threshold;
  refresh();
}

void SliceViewer::setWindow(const WindowLevel& window) {
  window_ = window;
  window_.width = std::max(window_.width, 1.0);
  refresh();
}

void SliceViewer::setSlab(const Slab& slab) {
  slab_ = slab;
  slab_.thickness_mm =
      std::clamp(std::isfinite(slab.thickness_mm) ? slab.thickness_mm : 0.0, 0.0, 100.0);
  refresh();
}

void SliceViewer::setSlabOn(bool on) {
  slabOn_ = on;
  refresh();
}

void SliceViewer::setMeasureLines(std::vector<MeasureLine> lines) {
  lines_ = std::move(lines);
  dragging_.reset();
  update();
}

double SliceViewer::planeToleranceMm() const {
  return cursor_ ? 0.5 * cursor_->sliceStepMm(orientation_) + 1e-6 : 0.0;
}

std::vector<std::size_t> SliceViewer::visibleMeasureLines() const {
  std::vector<std::size_t> out;
  if (!cursor_ || image_.isNull()) {
    return out;
  }
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    if (inPlane(frame_, lines_[i], planeToleranceMm())) {
      out.push_back(i);
    }
  }
  return out;
}

void SliceViewer::paintMeasureLines(QPainter& p) const {
  for (const std::size_t i : visibleMeasureLines()) {
    const MeasureLine& l = lines_[i];
    const auto a = SliceCursor::lpsToPixel(frame_, l.from_lps);
    const auto b = SliceCursor::lpsToPixel(frame_, l.to_lps);
    const QPointF wa = sliceToWidget({a[0], a[1]});
    const QPointF wb = sliceToWidget({b[0], b[1]});
    const QColor c(l.rgb[0], l.rgb[1], l.rgb[2]);
    p.setPen(QPen(c, 1.5));
    p.drawLine(wa, wb);
    for (const QPointF& e : {wa, wb}) {
      p.drawRect(QRectF(e.x() - 3.0, e.y() - 3.0, 6.0, 6.0));  // a handle to drag
    }
    p.drawText(wb + QPointF(6.0, -4.0),
               QString("%1 mm").arg(norm(l.to_lps - l.from_lps), 0, 'f', 1));
  }
}

void SliceViewer::refresh() {
  if (!volume_ || !cursor_) {
    image_ = QImage();
    update();
    return;
  }
  const Vec3& s = volume_->geometry().spacing();
  frame_ = cursor_->frame(orientation_, std::min({s[0], s[1], s[2]}));
  const std::vector<float> values =
      resliceValues(*volume_, frame_, -1024.0F, slabOn_ ? slab_ : Slab{});
  std::vector<std::uint16_t> labels;
  if (labels_) {
    labels = resliceLabels(*labels_, frame_);
  }
  std::vector<std::uint8_t> rgb =
      paintSlice(values, window_, labels_ ? &labels : nullptr, labels_.get(), labelOpacity_);
  if (probability_) {
    // Heat colours (red -> yellow with p), alpha = opacity x p above the threshold.
    const std::vector<float> p = resliceValues(*probability_, frame_, 0.0F);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double v = std::clamp(static_cast<double>(p[i]), 0.0, 1.0);
      if (v <= probabilityThreshold_) {
        continue;
      }
      const double a = probabilityOpacity_ * v;
      const double heat[3] = {255.0, 255.0 * v, 0.0};
      for (std::size_t c = 0; c < 3; ++c) {
        rgb[3 * i + c] =
            static_cast<std::uint8_t>(std::lround((1.0 - a) * rgb[3 * i + c] + a * heat[c]));
      }
    }
  }
  image_ = QImage(frame_.width, frame_.height, QImage::Format_RGB888);
  for (int y = 0; y < frame_.height; ++y) {
    std::copy_n(
        rgb.data() + 3 * static_cast<std::size_t>(y) * static_cast<std::size_t>(frame_.width),
        3 * frame_.width, image_.scanLine(y));
  }
  update();
}

double SliceViewer::scale() const {
  if (image_.isNull()) {
    return 1.0;
  }
  const double fit = std::min(static_cast<double>(width()) / image_.width(),
                              static_cast<double>(height()) / image_.height());
  return fit * zoom_;
}

QPointF SliceViewer::offset() const {
  const double s = scale();
  return {0.5 * (width() - s * image_.width()) + pan_.x(),
          0.5 * (height() - s * image_.height()) + pan_.y()};
}

QPointF SliceViewer::widgetToSlice(const QPointF& p) const {
  const double s = scale();
  const QPointF o = offset();
  // Pixel centres of the slice picture sit at integer (u, v).
  return {(p.x() - o.x()) / s - 0.5, (p.y() - o.y()) / s - 0.5};
}

QPointF SliceViewer::sliceToWidget(const QPointF& uv) const {
  const double s = scale();
  const QPointF o = offset();
  return {o.x() + (uv.x() + 0.5) * s, o.y() + (uv.y() + 0.5) * s};
}

void SliceViewer::paintEvent(QPaintEvent* /*event*/) {
  QPainter p(this);
  p.fillRect(rect(), Qt::black);
  if (image_.isNull()) {
    return;
  }
  const double s = scale();
  const QPointF o = offset();
  p.setRenderHint(QPainter::SmoothPixmapTransform, zoom_ < 2.0);
  p.drawImage(QRectF(o.x(), o.y(), s * image_.width(), s * image_.height()), image_);
  // Cursor cross-hair.
  const auto c = SliceCursor::lpsToPixel(frame_, cursor_->position());
  const QPointF w = sliceToWidget({c[0], c[1]});
  p.setPen(QPen(QColor(255, 200, 0, 180), 1));
  p.drawLine(QPointF(w.x(), 0), QPointF(w.x(), height()));
  p.drawLine(QPointF(0, w.y()), QPointF(width(), w.y()));
  paintMeasureLines(p);
  // Orientation labels and slice position.
  const OrientationLabels l = SliceCursor::labels(orientation_);
  p.setPen(Qt::white);
  p.drawText(QRectF(4, 0, 20, height()), Qt::AlignVCenter | Qt::AlignLeft,
             QString::fromStdString(l.left));
  p.drawText(QRectF(width() - 24, 0, 20, height()), Qt::AlignVCenter | Qt::AlignRight,
             QString::fromStdString(l.right));
  p.drawText(QRectF(0, 2, width(), 16), Qt::AlignHCenter | Qt::AlignTop,
             QString::fromStdString(l.top));
  p.drawText(QRectF(0, height() - 18, width(), 16), Qt::AlignHCenter | Qt::AlignBottom,
             QString::fromStdString(l.bottom));
  const char* axis = orientation_ == SliceOrientation::Axial     ? "S"
                     : orientation_ == SliceOrientation::Coronal ? "P"
                                                                 : "L";
  QString slab;
  if (slabOn_ && slab_.thickness_mm > 0.0) {
    slab = QString("  %1 %2 mm")
               .arg(QString::fromUtf8(toString(slab_.mode).data()).toUpper())
               .arg(slab_.thickness_mm, 0, 'f', 0);
  }
  p.drawText(QPointF(6, 16), QString("%1 %2 mm  %3 %4/%5%6")
                                 .arg(axis)
                                 .arg(cursor_->slicePositionMm(orientation_), 0, 'f', 1)
                                 .arg(QString::fromStdString(window_.name))
                                 .arg(window_.width, 0, 'f', 0)
                                 .arg(window_.center, 0, 'f', 0)
                                 .arg(slab));
  // Scale bar: 10 or 50 mm, whichever fits a quarter of the width.
  const double mmPerPixel = norm(frame_.right) / s;
  const double bar = 50.0 / mmPerPixel < 0.25 * width() ? 50.0 : 10.0;
  const double px = bar / mmPerPixel;
  p.drawLine(QPointF(width() - 10 - px, height() - 24), QPointF(width() - 10, height() - 24));
  p.drawText(QPointF(width() - 10 - px, height() - 28), QString("%1 mm").arg(bar, 0, 'f', 0));
}

void SliceViewer::scroll(int steps) {
  if (!cursor_) {
    return;
  }
  cursor_->scroll(orientation_, steps);
  refresh();
  emit cursorMoved();
}

void SliceViewer::wheelEvent(QWheelEvent* event) {
  const int steps = event->angleDelta().y() / 120;
  if (event->modifiers() & Qt::ControlModifier) {
    zoom_ = std::clamp(zoom_ * std::pow(1.25, steps), 0.25, 16.0);
    update();
  } else if (steps != 0) {
    scroll(steps);
  }
  event->accept();
}

void SliceViewer::keyPressEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_PageUp) {
    scroll(1);
  } else if (event->key() == Qt::Key_PageDown) {
    scroll(-1);
  } else if (event->key() == Qt::Key_S) {
    setSlabOn(!slabOn_);  // thin-slab reading on and off
  } else if (event->key() >= Qt::Key_1 && event->key() <= Qt::Key_4) {
    // 1 Lung, 2 Mediastinum, 3 Bone, 4 Soft tissue.
    setWindow(ctWindowPresets()[static_cast<std::size_t>(event->key() - Qt::Key_1)]);
  } else {
    QWidget::keyPressEvent(event);
  }
}

void SliceViewer::mousePressEvent(QMouseEvent* event) {
  lastMouse_ = event->position();
  if (event->button() != Qt::LeftButton || !cursor_ || image_.isNull()) {
    return;
  }
  const QPointF uv = widgetToSlice(event->position());
  // An endpoint within 6 screen pixels is grabbed instead of moving the cursor.
  const double tolerancePx = 6.0 / scale();
  dragging_ = (event->modifiers() & Qt::ShiftModifier)
                  ? std::nullopt
                  : pickEndpoint(frame_, lines_, uv.x(), uv.y(), tolerancePx, planeToleranceMm());
  if (dragging_) {
    return;
  }
  cursor_->click(frame_, uv.x(), uv.y());
  refresh();
  emit cursorMoved();
  if (event->modifiers() & Qt::ShiftModifier) {
    emit addNoduleRequested();
  }
}

void SliceViewer::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton && dragging_) {
    const auto index = static_cast<int>(dragging_->line);
    dragging_.reset();
    emit measureLineEdited(index);
  }
}

void SliceViewer::mouseMoveEvent(QMouseEvent* event) {
  const QPointF d = event->position() - lastMouse_;
  lastMouse_ = event->position();
  if ((event->buttons() & Qt::LeftButton) && dragging_) {
    const QPointF uv = widgetToSlice(event->position());
    moveEndpoint(frame_, lines_[dragging_->line], dragging_->to_end, uv.x(), uv.y());
    update();
  } else if ((event->buttons() & Qt::LeftButton) && cursor_) {
    const QPointF uv = widgetToSlice(event->position());
    cursor_->click(frame_, uv.x(), uv.y());
    refresh();
    emit cursorMoved();
  } else if (event->buttons() & Qt::RightButton) {
    window_.width = std::max(1.0, window_.width + 4.0 * d.x());
    window_.center += 2.0 * d.y();
    window_.name = "Custom";
    refresh();
  } else if (event->buttons() & Qt::MiddleButton) {
    pan_ += d;
    update();
  }
}

}  // namespace idv::views
