// The Lesions dock of a breast DCE study: one row per lesion of the tumour mask (name, side,
// volume in mL, largest diameter, kinetic type and initial rate, distances in mm to the skin,
// the chest wall and the nipple), sortable by any column; double-click or "Go to lesion" asks
// the plugin to move the cursor there and turn the 3D view to it; "Nipple at the cursor" asks it
// to take the cursor as the nipple of that breast (where the most anterior skin point is not).
#pragma once

#include <QWidget>

#include "idv/breast/DceAnalysis.h"

class QLabel;
class QPushButton;
class QTableWidget;

namespace idv::plugin {

class LesionsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit LesionsPanel(QWidget* parent = nullptr);

  /// Shows the analysis' lesions (in its order: largest first); `status` above the table.
  void setLesions(const std::vector<breast::LesionReport>& lesions, const QString& status);
  void clear(const QString& status);
  [[nodiscard]] int lesionCount() const;
  /// The lesion (index into the analysis' list) of the selected row, -1 without one.
  [[nodiscard]] int selectedLesion() const;
  void selectLesion(int lesion);
  [[nodiscard]] QString status() const;
  void setStatus(const QString& status);

 signals:
  void goToRequested(int lesion);
  void markNippleRequested();

 private:
  QLabel* status_ = nullptr;
  QTableWidget* table_ = nullptr;
  QPushButton* nipple_ = nullptr;
};

}  // namespace idv::plugin
