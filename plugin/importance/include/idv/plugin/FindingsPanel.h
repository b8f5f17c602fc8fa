// The findings panel: the sortable table of suspicious regions, multi-selection (the selected
// findings become the focus), "next finding" (selects the next row in the table's order, key N),
// "go to finding" (asks to move the slices and turn the 3D view to the best view), and the
// reader's decision on the selected findings: accept, reject, uncertain (the plugin's keys A, R,
// U), with a note.
#pragma once

#include <QWidget>
#include <vector>

#include "idv/plugin/FindingsModel.h"

class QLabel;
class QLineEdit;
class QSortFilterProxyModel;
class QTableView;

namespace idv::plugin {

class FindingsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit FindingsPanel(QWidget* parent = nullptr);

  void setFindings(std::vector<Finding> findings, const QString& status);
  /// Selected findings (indices into the findings), in table order.
  [[nodiscard]] std::vector<int> selected() const;
  /// Selects exactly these findings (indices into the findings).
  void select(const std::vector<int>& indices);
  /// Selects the row after the current one (wraps), and asks to go there.
  void nextFinding();
  [[nodiscard]] QTableView* table() const { return table_; }
  [[nodiscard]] const FindingsModel& model() const { return *model_; }
  /// Shows a reading of these findings (restored from its file, or new).
  void setReading(reading::Reading r);
  /// The decision for every selected finding (the current one when none is selected).
  void decideSelected(reading::Decision d);
  /// Adds a nodule the reader marked as the last row; returns its id. The caller updates the
  /// views and saves (no readingChanged).
  std::string addNodule(Finding f);
  /// The reader's long or short axis of a row (LPS mm endpoints); readingChanged follows.
  void editAxis(int row, bool long_axis, const Vec3& from_lps, const Vec3& to_lps);

 signals:
  void selectionChanged(const std::vector<int>& indices);
  void goToRequested(int index);
  /// A decision or note changed (the plugin saves the reading and updates the focus).
  void readingChanged();

 private:
  FindingsModel* model_ = nullptr;
  QSortFilterProxyModel* proxy_ = nullptr;
  QTableView* table_ = nullptr;
  QLabel* status_ = nullptr;
  QLineEdit* note_ = nullptr;
};

}  // namespace idv::plugin
