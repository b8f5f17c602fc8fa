// The importance-driven 3D view (Qt6): renders its scene off the UI thread with progressive
// refinement -- a coarse frame (1/4 size) at once, the full frame after it -- and cancels a
// frame as soon as the camera moves again, so the UI never blocks. Left drag rotates about the
// focal point (trackball), the wheel zooms, a middle drag pans. The renderer keeps its per-scene
// data between frames; only one frame is rendered at a time. A left click (no drag) picks, on
// the render thread, the first visible sample of the most important object under the pointer
// (signal picked, LPS mm); Shift+click picks the same way and then asks to add a nodule there
// (markRequested). setMarker() shows the linked cursor as a cross. A scene with effects.labels
// gets its focus objects' labels drawn by Qt over every frame (importance/LabelLayout.h, placed
// again for each camera; the renderer's own labels pass is left to files).
#pragma once

#include <QImage>
#include <QWidget>
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "idv/importance/LabelLayout.h"
#include "idv/importance/Renderer.h"

namespace idv::views {

class View3D : public QWidget {
  Q_OBJECT

 public:
  explicit View3D(QWidget* parent = nullptr);
  ~View3D() override;
  View3D(const View3D&) = delete;
  View3D& operator=(const View3D&) = delete;

  /// Takes the scene (its camera is the starting view) and renders it progressively.
  void setScene(importance::Scene scene);
  /// A new camera: the running frame is cancelled, a coarse then a full frame follow.
  void setCamera(const importance::Camera& camera);
  [[nodiscard]] importance::Camera camera() const;
  /// New opacity scales for the scene's objects (global VPImC): the renderer keeps its
  /// prepared data, the running frame is cancelled and the view rendered again.
  void setOpacityScales(const std::vector<double>& scales);
  /// The last frame shown and its downsampling (1: full quality).
  [[nodiscard]] const QImage& image() const { return image_; }
  [[nodiscard]] int imageDownsample() const { return imageDownsample_; }
  /// Serial number of the camera the last frame shows (increments with every setCamera).
  [[nodiscard]] std::uint64_t imageCameraSerial() const { return imageSerial_; }
  [[nodiscard]] std::uint64_t cameraSerial() const;
  [[nodiscard]] int framesCancelled() const { return cancelled_.load(); }
  /// True while a frame or a pick is pending or running.
  [[nodiscard]] bool busy() const;
  /// True when the image shown is the full-quality frame of the current camera. Its worker may
  /// still be finishing that frame when frameShown() arrives (it hands the image over first):
  /// a frameShown() handler asks this, not showsFinalFrame().
  [[nodiscard]] bool showsFinalImage() const {
    return imageDownsample_ == 1 && imageSerial_ == cameraSerial();
  }
  /// True when nothing is pending and the full-quality frame of the current camera is shown.
  [[nodiscard]] bool showsFinalFrame() const { return !busy() && showsFinalImage(); }
  /// Picks at a widget position (answer: picked(), after the running frame); `mark`: then
  /// markRequested() too, when the pick hits.
  void requestPick(const QPointF& widgetPos, bool mark = false);
  /// The linked cursor (LPS mm) drawn as a cross where it projects; hidden when unset.
  void setMarker(const Vec3& lps);
  /// The labels drawn with the last paint (widget pixels; empty without effects.labels).
  [[nodiscard]] const std::vector<importance::PlacedLabel>& labels() const { return placed_; }
  /// Widget position of the marker, when it projects inside the view.
  [[nodiscard]] std::optional<QPointF> markerPosition() const;

 signals:
  void frameShown();
  /// A pick hit object `object` (index into the scene's objects) at LPS (x, y, z) mm.
  void picked(double x, double y, double z, int object);
  /// After picked(), for a Shift+click: the reader asks to add a nodule at that point.
  void markRequested(double x, double y, double z);
  /// A pick met nothing visible.
  void pickMissed();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  struct Request {
    importance::Camera camera;
    std::uint64_t serial = 0;
    bool coarseOnly = false;  // while dragging: no full frame until the drag ends
  };
  void post(bool coarseOnly);
  void worker();
  /// False when the frame is older or coarser than the one shown (then it is dropped).
  bool show(const QImage& image, int downsample, std::uint64_t serial);

  std::unique_ptr<importance::Renderer> renderer_;
  importance::Camera camera_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  Request pending_;
  bool hasPending_ = false;
  bool hasPick_ = false;
  bool pickMark_ = false;
  importance::Camera pickCamera_;
  QPointF pickPixel_;
  bool rendering_ = false;
  bool stop_ = false;
  std::uint64_t serial_ = 0;
  std::atomic<bool> cancel_{false};
  std::atomic<int> cancelled_{0};
  std::thread thread_;
  QImage image_;
  int imageDownsample_ = 0;
  std::uint64_t imageSerial_ = 0;
  QPointF lastMouse_;
  QPointF pressMouse_;
  bool dragging_ = false;
  std::optional<Vec3> marker_;
  std::vector<importance::LabelRequest> labelRequests_;  ///< of the scene's focus objects
  Geometry labelGrid_;
  std::vector<importance::PlacedLabel> placed_;
  std::optional<importance::PixelBox> content_;  ///< the shown frame's content (widget pixels)
};

}  // namespace idv::views
