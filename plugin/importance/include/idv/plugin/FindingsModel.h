// The findings table of the importance-driven plugin: one row per suspicious region with the
// reader's decision and note, its probability, diameter (mm), volume (mm^3), type, lung side and
// centre (LPS mm). The decisions live in a reading::Reading the model holds and edits. Sorting by a
// column sorts by its number (Qt::UserRole), not by the displayed text.
#pragma once

#include <QAbstractTableModel>
#include <vector>

#include "idv/core/Finding.h"
#include "idv/reading/Reading.h"

namespace idv::plugin {

class FindingsModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  /// Axes: long x short axis (mm) as radiologists report them (sorted by the long axis);
  /// Diameter: the segmentation's equivalent-sphere diameter.
  enum Column {
    Id,
    Decision,
    Probability,
    Axes,
    Diameter,
    Volume,
    Type,
    Attachment,
    Side,
    Position,
    Note,
    ColumnCount
  };

  explicit FindingsModel(QObject* parent = nullptr);

  void setFindings(std::vector<Finding> findings);
  [[nodiscard]] const std::vector<Finding>& findings() const { return findings_; }
  /// The reading the Decision and Note columns show (a restored one, or a new one).
  void setReading(reading::Reading r);
  [[nodiscard]] const reading::Reading& reading() const { return reading_; }
  void decide(int row, reading::Decision d);
  void setNote(int row, const QString& note);

  [[nodiscard]] int rowCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] int columnCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] QVariant data(const QModelIndex& index, int role) const override;
  [[nodiscard]] QVariant headerData(int section, Qt::Orientation orientation,
                                    int role) const override;

 private:
  void changedRow(int row);

  std::vector<Finding> findings_;
  reading::Reading reading_;
};

}  // namespace idv::plugin
