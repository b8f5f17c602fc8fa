#include "idv/plugin/FindingsModel.h"

namespace idv::plugin {

Vec3 findingViewPoint(const Finding& f) {
  Vec3 p = f.center_lps;
  if (f.long_axis.length_mm > 0.0) {
    p[2] = 0.5 * (f.long_axis.from_lps[2] + f.long_axis.to_lps[2]);
  }
  return p;
}

FindingsModel::FindingsModel(QObject* parent) : QAbstractTableModel(parent) {}

void FindingsModel::setFindings(std::vector<Finding> findings) {
  beginResetModel();
  findings_ = std::move(findings);
  endResetModel();
}

void FindingsModel::setReading(reading::Reading r) {
  beginResetModel();
  reading_ = std::move(r);
  endResetModel();
}

const Finding& FindingsModel::at(int row) const {
  const auto r = static_cast<std::size_t>(row);
  return r < findings_.size() ? findings_[r] : reading_.addedNodules()[r - findings_.size()];
}

bool FindingsModel::isAdded(int row) const {
  return row >= static_cast<int>(findings_.size()) && row < rowCount();
}

std::vector<Finding> FindingsModel::allFindings() const {
  std::vector<Finding> all = findings_;
  all.insert(all.end(), reading_.addedNodules().begin(), reading_.addedNodules().end());
  return all;
}

Finding FindingsModel::reportedAt(int row) const {
  Finding f = at(row);
  const reading::FindingDecision d = reading_.decisionOf(f.id);
  if (d.long_axis) {
    f.long_axis = *d.long_axis;
  }
  if (d.short_axis) {
    f.short_axis = *d.short_axis;
  }
  return f;
}

void FindingsModel::decide(int row, reading::Decision d) {
  if (row < 0 || row >= rowCount()) {
    return;
  }
  reading_.decide(at(row).id, d);
  changedRow(row);
}

void FindingsModel::setNote(int row, const QString& note) {
  if (row < 0 || row >= rowCount()) {
    return;
  }
  reading_.setNote(at(row).id, note.toStdString());
  changedRow(row);
}

std::string FindingsModel::addNodule(Finding f) {
  const int row = rowCount();
  beginInsertRows({}, row, row);
  std::string id = reading_.addNodule(std::move(f));
  endInsertRows();
  return id;
}

void FindingsModel::editAxis(int row, bool long_axis, const Vec3& from_lps, const Vec3& to_lps) {
  if (row < 0 || row >= rowCount()) {
    return;
  }
  const std::string& id = at(row).id;
  if (long_axis) {
    reading_.editLongAxis(id, from_lps, to_lps);
  } else {
    reading_.editShortAxis(id, from_lps, to_lps);
  }
  changedRow(row);
}

void FindingsModel::changedRow(int row) {
  emit dataChanged(index(row, 0), index(row, ColumnCount - 1));
}

int FindingsModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(findings_.size() + reading_.addedNodules().size());
}

int FindingsModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : ColumnCount;
}

QVariant FindingsModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) {
    return {};
  }
  const Finding f = reportedAt(index.row());
  const bool added = isAdded(index.row());
  const reading::FindingDecision decision = reading_.decisionOf(f.id);
  if (role == Qt::UserRole) {
    switch (index.column()) {
      case Id:
        return index.row();
      case Decision:
        return static_cast<int>(decision.decision);
      case Note:
        return QString::fromStdString(decision.note);
      case Probability:
        return added ? -1.0 : f.probability;
      case Axes:
        return f.long_axis.length_mm;
      case Diameter:
        return f.diameter_mm;
      case Volume:
        return f.volume_mm3;
      case Type:
        return QString::fromUtf8(toString(f.type).data());
      case Attachment:
        return QString::fromUtf8(toString(f.attachment).data());
      case Side:
        return QString::fromUtf8(toString(f.side).data());
      case Position:
        return f.center_lps[2];
      default:
        return {};
    }
  }
  if (role == Qt::TextAlignmentRole) {
    return index.column() == Type || index.column() == Side || index.column() == Id ||
                   index.column() == Attachment || index.column() == Decision ||
                   index.column() == Note
               ? QVariant(Qt::AlignLeft | Qt::AlignVCenter)
               : QVariant(Qt::AlignRight | Qt::AlignVCenter);
  }
  if (role != Qt::DisplayRole) {
    return {};
  }
  switch (index.column()) {
    case Id:
      return QString::fromStdString(f.id);
    case Decision:
      if (added) {  // counts as accepted unless struck out again
        return decision.decision == reading::Decision::Rejected ? QStringLiteral("added, rejected")
                                                                : QStringLiteral("added");
      }
      return decision.decision == reading::Decision::Pending
                 ? QStringLiteral("-")
                 : QString::fromUtf8(reading::toString(decision.decision).data());
    case Note:
      return QString::fromStdString(decision.note);
    case Probability:
      return added ? QStringLiteral("reader") : QString::number(f.probability, 'f', 2);
    case Axes:
      return f.long_axis.length_mm > 0.0
                 ? QStringLiteral("%1 × %2%3")
                       .arg(f.long_axis.length_mm, 0, 'f', 1)
                       .arg(f.short_axis.length_mm, 0, 'f', 1)
                       .arg(decision.long_axis || decision.short_axis ? QStringLiteral(" (edited)")
                                                                      : QString())
                 : QStringLiteral("-");
    case Diameter:
      return QString::number(f.diameter_mm, 'f', 1);
    case Volume:
      return QString::number(f.volume_mm3, 'f', 0);
    case Type:
      return QString::fromUtf8(toString(f.type).data());
    case Attachment:
      return QString::fromUtf8(toString(f.attachment).data());
    case Side:
      return QString::fromUtf8(toString(f.side).data());
    case Position:
      return QStringLiteral("%1, %2, %3")
          .arg(f.center_lps[0], 0, 'f', 1)
          .arg(f.center_lps[1], 0, 'f', 1)
          .arg(f.center_lps[2], 0, 'f', 1);
    default:
      return {};
  }
}

QVariant FindingsModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (role != Qt::DisplayRole || orientation != Qt::Horizontal) {
    return {};
  }
  switch (section) {
    case Id:
      return QStringLiteral("ID");
    case Decision:
      return QStringLiteral("Decision");
    case Note:
      return QStringLiteral("Note");
    case Probability:
      return QStringLiteral("p");
    case Axes:
      return QStringLiteral("Long × short (mm)");
    case Diameter:
      return QStringLiteral("Sphere-eq. (mm)");
    case Volume:
      return QStringLiteral("Volume (mm³)");
    case Type:
      return QStringLiteral("Type");
    case Attachment:
      return QStringLiteral("Attachment");
    case Side:
      return QStringLiteral("Side");
    case Position:
      return QStringLiteral("Centre L, P, S (mm)");
    default:
      return {};
  }
}

}  // namespace idv::plugin
