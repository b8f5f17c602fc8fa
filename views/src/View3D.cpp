#include "idv/views/View3D.h"

#include <QFontMetricsF>
#include <QMetaObject>
#include <QMouseEvent>
#include <QPainter>
#include <QPen>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "idv/core/Errors.h"

namespace idv::views {
namespace {

QImage toQImage(const importance::RgbaImage& img, const std::array<double, 3>& bg) {
  QImage q(img.width, img.height, QImage::Format_RGB888);
  for (int y = 0; y < img.height; ++y) {
    uchar* row = q.scanLine(y);
    for (int x = 0; x < img.width; ++x) {
      const importance::Rgba& p = img.at(x, y);
      const float t = 1.0F - std::clamp(p.a, 0.0F, 1.0F);
      const float c[3] = {p.r + t * static_cast<float>(bg[0]), p.g + t * static_cast<float>(bg[1]),
                          p.b + t * static_cast<float>(bg[2])};
      for (int k = 0; k < 3; ++k) {
        row[3 * x + k] = static_cast<uchar>(std::lround(255.0F * std::clamp(c[k], 0.0F, 1.0F)));
      }
    }
  }
  return q;
}

/// Rotates v about the unit axis by angle (rad), Rodrigues.
Vec3 rotate(const Vec3& v, const Vec3& axis, double angle) {
  return std::cos(angle) * v + std::sin(angle) * cross(axis, v) +
         (dot(axis, v) * (1.0 - std::cos(angle))) * axis;
}

}  // namespace

View3D::View3D(QWidget* parent) : QWidget(parent), thread_([this] { worker(); }) {
  setMinimumSize(128, 128);
  setFocusPolicy(Qt::StrongFocus);
}

View3D::~View3D() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    cancel_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void View3D::setScene(importance::Scene scene) {
  labelRequests_.clear();
  if (scene.effects.labels) {  // drawn here, crisp over previews too
    labelRequests_ = importance::focusLabels(scene);
    labelGrid_ = scene.geometry();
    scene.effects.labels = false;
  }
  {
    std::unique_lock<std::mutex> lock(mutex_);
    // Wait for a running frame to end before the renderer is replaced.
    cancel_ = true;
    hasPending_ = false;
    wake_.wait(lock, [this] { return !rendering_; });
    camera_ = scene.camera;
    auto next = std::make_unique<importance::Renderer>(std::move(scene));
    if (renderer_) {
      next->reuseGradients(*renderer_);  // the same study's bricks are not built again
    }
    renderer_ = std::move(next);
  }
  post(false);
}

void View3D::setOpacityScales(const std::vector<double>& scales) {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    cancel_ = true;
    hasPending_ = false;
    wake_.wait(lock, [this] { return !rendering_; });
    if (renderer_) {
      renderer_->setOpacityScales(scales);
    }
  }
  post(false);
}

void View3D::setCamera(const importance::Camera& camera) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    camera_ = camera;
  }
  post(false);
}

importance::Camera View3D::camera() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return camera_;
}

std::uint64_t View3D::cameraSerial() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return serial_;
}

bool View3D::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return hasPending_ || hasPick_ || rendering_;
}

void View3D::requestPick(const QPointF& widgetPos, bool mark) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!renderer_) {
      return;
    }
    pickCamera_ = camera_;
    pickCamera_.width = std::max(16, width());
    pickCamera_.height = std::max(16, height());
    pickPixel_ = {widgetPos.x() * pickCamera_.width / std::max(1, width()) - 0.5,
                  widgetPos.y() * pickCamera_.height / std::max(1, height()) - 0.5};
    hasPick_ = true;
    pickMark_ = mark;
  }
  wake_.notify_all();
}

void View3D::setMarker(const Vec3& lps) {
  marker_ = lps;
  update();
}

std::optional<QPointF> View3D::markerPosition() const {
  if (!marker_) {
    return std::nullopt;
  }
  importance::Camera c = camera();
  c.width = std::max(16, width());
  c.height = std::max(16, height());
  const auto px = c.project(*marker_);
  if (!px || (*px)[0] < 0 || (*px)[1] < 0 || (*px)[0] > width() || (*px)[1] > height()) {
    return std::nullopt;
  }
  return QPointF((*px)[0] + 0.5, (*px)[1] + 0.5);
}

void View3D::post(bool coarseOnly) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!renderer_) {
      return;
    }
    pending_.camera = camera_;
    pending_.camera.width = std::max(16, width());
    pending_.camera.height = std::max(16, height());
    pending_.serial = ++serial_;
    pending_.coarseOnly = coarseOnly;
    hasPending_ = true;
    cancel_ = true;  // the running frame shows an old camera: abandon it
  }
  wake_.notify_all();
}

void View3D::worker() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || hasPending_ || hasPick_; });
    if (stop_) {
      return;
    }
    if (hasPick_) {
      // Between frames, on this thread: the renderer is never used by two threads at once.
      hasPick_ = false;
      rendering_ = true;
      importance::Renderer* renderer = renderer_.get();
      const importance::Camera cam = pickCamera_;
      const QPointF px = pickPixel_;
      const bool mark = pickMark_;
      lock.unlock();
      std::optional<importance::PickResult> hit;
      try {
        hit = renderer->pick(cam, px.x(), px.y());
      } catch (const std::exception&) {
        hit.reset();
      }
      QMetaObject::invokeMethod(
          this,
          [this, hit, mark] {
            if (hit) {
              emit picked(hit->lps[0], hit->lps[1], hit->lps[2], hit->object);
              if (mark) {
                emit markRequested(hit->lps[0], hit->lps[1], hit->lps[2]);
              }
            } else {
              emit pickMissed();
            }
          },
          Qt::QueuedConnection);
      lock.lock();
      rendering_ = false;
      wake_.notify_all();
      continue;
    }
    const Request r = pending_;
    hasPending_ = false;
    cancel_ = false;
    rendering_ = true;
    importance::Renderer* renderer = renderer_.get();
    const std::array<double, 3> bg = renderer->scene().background;
    lock.unlock();
    for (const int ds : {4, 1}) {
      if (ds == 1 && r.coarseOnly) {
        break;
      }
      try {
        importance::RenderOptions o;
        o.downsample = ds;
        o.cancel = &cancel_;
        const importance::RgbaImage img = renderer->render(&r.camera, nullptr, o);
        const QImage q = toQImage(img, bg);
        // What the picture shows, in full-size pixels: the labels go around it.
        std::optional<importance::PixelBox> content = importance::contentBox(img);
        if (content) {
          for (double& v : *content) {
            v *= static_cast<double>(ds);
          }
        }
        QMetaObject::invokeMethod(
            this,
            [this, q, ds, content, serial = r.serial] {
              if (show(q, ds, serial)) {
                content_ = content;
              }
            },
            Qt::QueuedConnection);
      } catch (const Cancelled&) {
        ++cancelled_;
        break;
      } catch (const std::exception&) {
        break;  // a scene that cannot render leaves the last image
      }
    }
    lock.lock();
    rendering_ = false;
    wake_.notify_all();
  }
}

bool View3D::show(const QImage& image, int downsample, std::uint64_t serial) {
  if (serial < imageSerial_ || (serial == imageSerial_ && downsample > imageDownsample_)) {
    return false;  // an older camera or a coarser frame than the one shown
  }
  image_ = image;
  imageDownsample_ = downsample;
  imageSerial_ = serial;
  update();
  emit frameShown();
  return true;
}

void View3D::paintEvent(QPaintEvent* /*event*/) {
  QPainter p(this);
  p.fillRect(rect(), Qt::black);
  if (!image_.isNull()) {
    p.setRenderHint(QPainter::SmoothPixmapTransform, true);
    p.drawImage(rect(), image_);
  }
  if (const auto m = markerPosition()) {
    p.setPen(QPen(QColor(255, 220, 0), 1.5));
    const double r = 8.0;
    p.drawLine(QPointF(m->x() - r, m->y()), QPointF(m->x() - 2, m->y()));
    p.drawLine(QPointF(m->x() + 2, m->y()), QPointF(m->x() + r, m->y()));
    p.drawLine(QPointF(m->x(), m->y() - r), QPointF(m->x(), m->y() - 2));
    p.drawLine(QPointF(m->x(), m->y() + 2), QPointF(m->x(), m->y() + r));
  }
  placed_.clear();
  if (!labelRequests_.empty()) {
    importance::Camera c = camera();
    c.width = std::max(16, width());
    c.height = std::max(16, height());
    const QFontMetricsF metrics(font());
    constexpr double pad = 3.0;
    placed_ = importance::layoutLabels(
        labelRequests_, c, content_.value_or(importance::projectedBox(c, labelGrid_)),
        [&](const std::string& text) -> std::array<double, 2> {
          return {metrics.horizontalAdvance(QString::fromStdString(text)) + 2.0 * pad,
                  metrics.height() + 2.0 * pad};
        });
    p.setRenderHint(QPainter::Antialiasing, true);
    const QColor leader(242, 230, 115);
    for (const importance::PlacedLabel& l : placed_) {
      // Pixel centres at integers in the camera's image: +0.5 in widget coordinates.
      const QPointF anchor(l.anchor_x + 0.5, l.anchor_y + 0.5);
      p.setPen(QPen(leader, 1.2));
      p.drawLine(anchor, QPointF(l.leader_x, l.leader_y));
      p.setBrush(leader);
      p.drawEllipse(anchor, 2.0, 2.0);
      const QRectF box(l.box_x, l.box_y, l.box_w, l.box_h);
      p.setBrush(QColor(0, 0, 0, 150));
      p.drawRect(box);
      p.setPen(Qt::white);
      p.drawText(box, Qt::AlignCenter, QString::fromStdString(l.text));
    }
  }
}

void View3D::resizeEvent(QResizeEvent* /*event*/) {
  post(false);
}

void View3D::mousePressEvent(QMouseEvent* event) {
  lastMouse_ = event->position();
  pressMouse_ = event->position();
  dragging_ = true;
}

void View3D::mouseMoveEvent(QMouseEvent* event) {
  if (!dragging_) {
    return;
  }
  const QPointF fromPress = event->position() - pressMouse_;
  if (std::abs(fromPress.x()) + std::abs(fromPress.y()) < 3.0 && lastMouse_ == pressMouse_) {
    return;  // still a click: the camera moves once the pointer leaves a 3-pixel radius
  }
  const QPointF d = event->position() - lastMouse_;
  lastMouse_ = event->position();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Vec3 right;
    Vec3 up;
    camera_.basis(right, up);
    if (event->buttons() & Qt::LeftButton) {
      // Trackball: horizontal drag about the view-up, vertical about the right axis.
      Vec3 v = camera_.position - camera_.focal_point;
      const double ax = -d.x() * 0.01;
      const double ay = -d.y() * 0.01;
      v = rotate(v, up, ax);
      camera_.view_up = rotate(up, right, ay);
      v = rotate(v, right, ay);
      camera_.position = camera_.focal_point + v;
    } else if (event->buttons() & Qt::MiddleButton) {
      const double mm = camera_.pixelSizeAt(norm(camera_.position - camera_.focal_point)) *
                        static_cast<double>(camera_.height) / std::max(1, height());
      const Vec3 shift = (-d.x() * mm) * right + (d.y() * mm) * up;
      camera_.position = camera_.position + shift;
      camera_.focal_point = camera_.focal_point + shift;
    }
  }
  post(true);
}

void View3D::mouseReleaseEvent(QMouseEvent* event) {
  dragging_ = false;
  const QPointF moved = event->position() - pressMouse_;
  if (event->button() == Qt::LeftButton && std::abs(moved.x()) + std::abs(moved.y()) < 3.0) {
    // A click, not a drag: the camera did not move. Shift: a nodule to add there.
    requestPick(event->position(), (event->modifiers() & Qt::ShiftModifier) != 0);
    return;
  }
  post(false);  // full quality when still
}

void View3D::wheelEvent(QWheelEvent* event) {
  const double steps = event->angleDelta().y() / 120.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const double f = std::pow(0.9, steps);
    camera_.position = camera_.focal_point + f * (camera_.position - camera_.focal_point);
    camera_.parallel_scale_mm *= f;
  }
  post(false);
  event->accept();
}

}  // namespace idv::views
