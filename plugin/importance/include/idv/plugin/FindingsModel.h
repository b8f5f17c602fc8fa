// The findings table of the importance-driven plugin: one row per suspicious region with its
// probability, diameter (mm), volume (mm^3), type, lung side and centre (LPS mm). Sorting by a
// column sorts by its number (Qt::UserRole), not by the displayed text.
#pragma once

#include <QAbstractTableModel>
#include <vector>

#include "idv/core/Finding.h"

namespace idv::plugin {

class FindingsModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  /// Axes: long x short axis (mm) as radiologists report them (sorted by the long axis);
  /// Diameter: the segmentation's equivalent-sphere diameter.
  enum Column {
    Id,
    Probability,
    Axes,
    Diameter,
    Volume,
    Type,
    Attachment,
    Side,
    Position,
    ColumnCount
  };

  explicit FindingsModel(QObject* parent = nullptr);

  void setFindings(std::vector<Finding> findings);
  [[nodiscard]] const std::vector<Finding>& findings() const { return findings_; }

  [[nodiscard]] int rowCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] int columnCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] QVariant data(const QModelIndex& index, int role) const override;
  [[nodiscard]] QVariant headerData(int section, Qt::Orientation orientation,
                                    int role) const override;

 private:
  std::vector<Finding> findings_;
};

}  // namespace idv::plugin
