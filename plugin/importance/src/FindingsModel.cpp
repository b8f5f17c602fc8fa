#include "idv/plugin/FindingsModel.h"

namespace idv::plugin {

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

void FindingsModel::decide(int row, reading::Decision d) {
  if (row < 0 || row >= rowCount()) {
    return;
  }
  reading_.decide(findings_[static_cast<std::size_t>(row)].id, d);
  changedRow(row);
}

void FindingsModel::setNote(int row, const QString& note) {
  if (row < 0 || row >= rowCount()) {
    return;
  }
  reading_.setNote(findings_[static_cast<std::size_t>(row)].id, note.toStdString());
  changedRow(row);
}

void FindingsModel::changedRow(int row) {
  emit dataChanged(index(row, 0), index(row, ColumnCount - 1));
}

int FindingsModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(findings_.size());
}

int FindingsModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : ColumnCount;
}

QVariant FindingsModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) {
    return {};
  }
  const Finding& f = findings_[static_cast<std::size_t>(index.row())];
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
        return f.probability;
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
      return decision.decision == reading::Decision::Pending
                 ? QStringLiteral("-")
                 : QString::fromUtf8(reading::toString(decision.decision).data());
    case Note:
      return QString::fromStdString(decision.note);
    case Probability:
      return QString::number(f.probability, 'f', 2);
    case Axes:
      return f.long_axis.length_mm > 0.0 ? QStringLiteral("%1 × %2")
                                               .arg(f.long_axis.length_mm, 0, 'f', 1)
                                               .arg(f.short_axis.length_mm, 0, 'f', 1)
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
