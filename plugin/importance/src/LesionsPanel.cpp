#include "idv/plugin/LesionsPanel.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

namespace idv::plugin {
namespace {

enum Column { Name, Side, Volume, Diameter, Kinetics, Skin, ChestWall, Nipple, Columns };

/// Sorts numeric columns by their value (Qt::UserRole), not their text.
class Item : public QTableWidgetItem {
 public:
  using QTableWidgetItem::QTableWidgetItem;
  bool operator<(const QTableWidgetItem& other) const override {
    const QVariant a = data(Qt::UserRole);
    const QVariant b = other.data(Qt::UserRole);
    return a.isValid() && b.isValid() ? a.toDouble() < b.toDouble()
                                      : QTableWidgetItem::operator<(other);
  }
};

/// A number shown with `decimals`, "-" (sorted last) when missing.
Item* number(const std::optional<double>& v, int decimals) {
  auto* item = new Item(v ? QString::number(*v, 'f', decimals) : QStringLiteral("-"));
  item->setData(Qt::UserRole, v ? *v : 1e12);
  item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return item;
}

}  // namespace

LesionsPanel::LesionsPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("lesionsPanel");
  status_ = new QLabel(this);
  status_->setObjectName("lesionsStatus");
  table_ = new QTableWidget(0, Columns, this);
  table_->setObjectName("lesionsTable");
  table_->setHorizontalHeaderLabels({tr("Lesion"), tr("Side"), tr("Volume (mL)"),
                                     tr("Largest (mm)"), tr("Kinetics"), tr("Skin (mm)"),
                                     tr("Chest wall (mm)"), tr("Nipple (mm)")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  auto* go = new QPushButton(tr("Go to lesion"), this);
  go->setObjectName("goToLesion");
  nipple_ = new QPushButton(tr("Nipple at the cursor"), this);
  nipple_->setObjectName("markNipple");
  nipple_->setToolTip(
      tr("Take the cursor as the nipple of its breast (snapped to the skin within 10 mm) and "
         "measure the lesions again"));
  nipple_->setEnabled(false);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(go);
  buttons->addWidget(nipple_);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(status_);
  layout->addWidget(table_);
  layout->addLayout(buttons);
  connect(nipple_, &QPushButton::clicked, this, [this] { emit markNippleRequested(); });
  connect(go, &QPushButton::clicked, this, [this] {
    if (selectedLesion() >= 0) {
      emit goToRequested(selectedLesion());
    }
  });
  connect(table_, &QTableWidget::cellDoubleClicked, this, [this] {
    if (selectedLesion() >= 0) {
      emit goToRequested(selectedLesion());
    }
  });
}

void LesionsPanel::clear(const QString& status) {
  table_->setRowCount(0);
  nipple_->setEnabled(false);
  status_->setText(status);
}

QString LesionsPanel::status() const {
  return status_->text();
}

void LesionsPanel::setStatus(const QString& status) {
  status_->setText(status);
}

void LesionsPanel::setLesions(const std::vector<breast::LesionReport>& lesions,
                              const QString& status) {
  table_->setSortingEnabled(false);
  table_->setRowCount(static_cast<int>(lesions.size()));
  for (std::size_t n = 0; n < lesions.size(); ++n) {
    const breast::LesionReport& l = lesions[n];
    const auto row = static_cast<int>(n);
    auto* name = new Item(QString::fromStdString(l.lesion.name));
    name->setData(Qt::UserRole + 1, row);
    table_->setItem(row, Name, name);
    table_->setItem(row, Side,
                    new Item(l.measures.side == BodySide::Left ? tr("left") : tr("right")));
    table_->setItem(row, Volume, number(l.measures.volume_mm3 / 1000.0, 2));
    table_->setItem(row, Diameter, number(l.measures.largest_diameter_mm, 1));
    table_->setItem(
        row, Kinetics,
        new Item(l.curve.kinetics
                     ? QString("%1, %2").arg(QString::fromStdString(std::string(
                                                 breast::toString(l.curve.kinetics->type))),
                                             QString::fromStdString(std::string(
                                                 breast::toString(l.curve.kinetics->initial))))
                     : tr("unknown")));
    for (const auto& [column, value] : {std::pair{Skin, l.measures.distance_to_skin_mm},
                                        std::pair{ChestWall, l.measures.distance_to_chest_wall_mm},
                                        std::pair{Nipple, l.measures.distance_to_nipple_mm}}) {
      table_->setItem(row, column, number(value, 1));
    }
  }
  table_->setSortingEnabled(true);
  nipple_->setEnabled(!lesions.empty());
  status_->setText(status);
}

int LesionsPanel::lesionCount() const {
  return table_->rowCount();
}

int LesionsPanel::selectedLesion() const {
  const QList<QTableWidgetItem*> s = table_->selectedItems();
  for (QTableWidgetItem* item : s) {
    if (item->column() == Name) {
      return item->data(Qt::UserRole + 1).toInt();
    }
  }
  return -1;
}

void LesionsPanel::selectLesion(int lesion) {
  for (int row = 0; row < table_->rowCount(); ++row) {
    if (table_->item(row, Name)->data(Qt::UserRole + 1).toInt() == lesion) {
      table_->selectRow(row);
      return;
    }
  }
}

}  // namespace idv::plugin
