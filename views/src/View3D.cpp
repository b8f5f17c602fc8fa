#include "idv/views/View3D.h"

#include <QMetaObject>
#include <QMouseEvent>
#include <QPainter>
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
  {
    std::unique_lock<std::mutex> lock(mutex_);
    // Wait for a running frame to end before the renderer is replaced.
    cancel_ = true;
    hasPending_ = false;
    wake_.wait(lock, [this] { return !rendering_; });
    camera_ = scene.camera;
    renderer_ = std::make_unique<importance::Renderer>(std::move(scene));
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
  return hasPending_ || rendering_;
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
    wake_.wait(lock, [this] { return stop_ || hasPending_; });
    if (stop_) {
      return;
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
        QMetaObject::invokeMethod(
            this, [this, q, ds, serial = r.serial] { show(q, ds, serial); }, Qt::QueuedConnection);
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

void View3D::show(const QImage& image, int downsample, std::uint64_t serial) {
  if (serial < imageSerial_ || (serial == imageSerial_ && downsample > imageDownsample_)) {
    return;  // an older camera or a coarser frame than the one shown
  }
  image_ = image;
  imageDownsample_ = downsample;
  imageSerial_ = serial;
  update();
  emit frameShown();
}

void View3D::paintEvent(QPaintEvent* /*event*/) {
  QPainter p(this);
  p.fillRect(rect(), Qt::black);
  if (!image_.isNull()) {
    p.setRenderHint(QPainter::SmoothPixmapTransform, true);
    p.drawImage(rect(), image_);
  }
}

void View3D::resizeEvent(QResizeEvent* /*event*/) {
  post(false);
}

void View3D::mousePressEvent(QMouseEvent* event) {
  lastMouse_ = event->position();
  dragging_ = true;
}

void View3D::mouseMoveEvent(QMouseEvent* event) {
  if (!dragging_) {
    return;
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

void View3D::mouseReleaseEvent(QMouseEvent* /*event*/) {
  dragging_ = false;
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
