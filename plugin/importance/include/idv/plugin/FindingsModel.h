// The findings table of the importance-driven plugin: one row per suspicious region with the
// reader's decision and note, its probability, diameter (mm), volume (mm^3), type, lung side and
// centre (LPS mm) -- the detected findings first, then the nodules the reader added. The
// decisions, notes, redrawn axes and added nodules live in a reading::Reading the model holds
// and edits; the Axes column shows the reader's axes where redrawn. Sorting by a column sorts by
// its number (Qt::UserRole), not by the displayed text.
#pragma once

#include <QAbstractTableModel>
#include <vector>

#include "idv/core/Finding.h"
#include "idv/reading/Reading.h"

namespace idv::plugin {

/// Where the views go to show a finding: its centre (LPS mm), moved along S onto the axial slice
/// its long axis was measured on (so the axes show there and can be redrawn).
Vec3 findingViewPoint(const Finding& f);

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
  /// The detected findings (rows 0 .. n-1; the added nodules follow them).
  [[nodiscard]] const std::vector<Finding>& findings() const { return findings_; }
  /// Detected findings, then the added nodules: one per row, as the detector or the reader's
  /// click measured them.
  [[nodiscard]] std::vector<Finding> allFindings() const;
  /// The finding of a row as the report carries it (the reader's axes where redrawn).
  [[nodiscard]] Finding reportedAt(int row) const;
  [[nodiscard]] bool isAdded(int row) const;
  /// The reading the Decision and Note columns show (a restored one, or a new one).
  void setReading(reading::Reading r);
  [[nodiscard]] const reading::Reading& reading() const { return reading_; }
  void decide(int row, reading::Decision d);
  void setNote(int row, const QString& note);
  /// Adds a nodule the reader marked (a new last row); returns its id (A01, A02, ...).
  std::string addNodule(Finding f);
  /// The reader's long (or short) axis of a row, endpoints in LPS mm. Throws InputError for
  /// coinciding endpoints.
  void editAxis(int row, bool long_axis, const Vec3& from_lps, const Vec3& to_lps);

  [[nodiscard]] int rowCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] int columnCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] QVariant data(const QModelIndex& index, int role) const override;
  [[nodiscard]] QVariant headerData(int section, Qt::Orientation orientation,
                                    int role) const override;

 private:
  void changedRow(int row);
  [[nodiscard]] const Finding& at(int row) const;

  std::vector<Finding> findings_;
  reading::Reading reading_;
};

}  // namespace idv::plugin
