// The breast DCE-MRI panel: a phase slider for the 4D dataset, the enhancement curve (Qt Charts,
// relative enhancement in % against seconds) at the cursor or over the selected lesion with its
// type (persistent / plateau / washout), and the surgical measurements of the tumour (volume,
// largest diameter, distances to the skin, the chest wall and the nipple) with an STL export
// button; what the slice viewers show (phase or subtraction, kinetic map overlay) and what the
// 3D view's context is (phase, early subtraction, or the subtraction in kinetic colours).
#pragma once

#include <QWidget>
#include <memory>

#include "idv/breast/DceAnalysis.h"
#include "idv/plugin/Dataset.h"
#include "idv/plugin/TumourAnalysis.h"
#include "idv/plugin/WorkstationScene.h"

class QChartView;
class QCheckBox;
class QComboBox;
class QLabel;
class QLineSeries;
class QPushButton;
class QSlider;
class QValueAxis;

namespace idv::plugin {

class DcePanel : public QWidget {
  Q_OBJECT

 public:
  explicit DcePanel(QWidget* parent = nullptr);

  void setDataset(const std::shared_ptr<const Dataset>& dataset, std::size_t phase);
  void showCurve(const EnhancementCurve& curve, const QString& where);
  /// A lesion's curve and its measurements (volume, diameter, extents, distances to skin, chest
  /// wall and nipple).
  void showLesion(const breast::LesionReport& lesion, const std::vector<double>& times_s);
  [[nodiscard]] bool curveOverMask() const;
  [[nodiscard]] int phase() const;
  /// The curve's type as shown ("washout", ...; "" when unknown).
  [[nodiscard]] QString curveType() const { return curveType_; }
  [[nodiscard]] int curvePoints() const;
  /// The slice viewers show the subtraction (the shown phase minus the pre-contrast one).
  [[nodiscard]] bool showSubtraction() const;
  /// The slice viewers overlay the kinetic map.
  [[nodiscard]] bool showKineticMap() const;
  /// The 3D view's context.
  [[nodiscard]] DceContextKind context3d() const;
  void setContext3d(DceContextKind kind);

 signals:
  void phaseChanged(int phase);
  void curveSourceChanged();
  void exportStlRequested();
  void sliceDisplayChanged();
  void context3dChanged();

 private:
  QSlider* phase_ = nullptr;
  QLabel* phaseLabel_ = nullptr;
  QComboBox* source_ = nullptr;
  QChartView* chart_ = nullptr;
  QLineSeries* series_ = nullptr;
  QValueAxis* axisX_ = nullptr;
  QValueAxis* axisY_ = nullptr;
  QLabel* type_ = nullptr;
  QLabel* measures_ = nullptr;
  QPushButton* export_ = nullptr;
  QComboBox* display_ = nullptr;
  QCheckBox* kinetics_ = nullptr;
  QComboBox* context3d_ = nullptr;
  std::vector<double> times_;
  QString curveType_;
};

}  // namespace idv::plugin
