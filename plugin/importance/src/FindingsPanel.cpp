#include "idv/plugin/FindingsPanel.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSortFilterProxyModel>
#include <QTableView>
#include <QVBoxLayout>

#include <tuple>

namespace idv::plugin {

FindingsPanel::FindingsPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("findingsPanel");
  model_ = new FindingsModel(this);
  proxy_ = new QSortFilterProxyModel(this);
  proxy_->setSourceModel(model_);
  proxy_->setSortRole(Qt::UserRole);
  table_ = new QTableView(this);
  table_->setObjectName("findingsTable");
  table_->setModel(proxy_);
  table_->setSortingEnabled(true);
  table_->sortByColumn(FindingsModel::Probability, Qt::DescendingOrder);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  status_ = new QLabel(this);
  status_->setObjectName("findingsStatus");
  auto* next = new QPushButton(tr("Next finding"), this);
  next->setObjectName("nextFinding");
  auto* go = new QPushButton(tr("Go to finding"), this);
  go->setObjectName("goToFinding");
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(next);
  buttons->addWidget(go);
  // The reader's decision (the plugin gives them the keys A, R and U, as N and G).
  auto* decisions = new QHBoxLayout;
  for (const auto& [d, text, name] :
       {std::tuple{reading::Decision::Accepted, tr("Accept"), "acceptFinding"},
        std::tuple{reading::Decision::Rejected, tr("Reject"), "rejectFinding"},
        std::tuple{reading::Decision::Uncertain, tr("Uncertain"), "uncertainFinding"}}) {
    auto* b = new QPushButton(text, this);
    b->setObjectName(name);
    decisions->addWidget(b);
    const reading::Decision decision = d;
    connect(b, &QPushButton::clicked, this, [this, decision] { decideSelected(decision); });
  }
  note_ = new QLineEdit(this);
  note_->setObjectName("findingNote");
  note_->setPlaceholderText(tr("Note on the selected finding"));
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(status_);
  layout->addWidget(table_);
  layout->addLayout(buttons);
  layout->addLayout(decisions);
  layout->addWidget(note_);
  connect(note_, &QLineEdit::editingFinished, this, [this] {
    const std::vector<int> s = selected();
    if (s.empty()) {
      return;
    }
    const QString text = note_->text();
    if (QString::fromStdString(
            model_->reading().decisionOf(model_->reportedAt(s.front()).id).note) == text) {
      return;
    }
    model_->setNote(s.front(), text);
    emit readingChanged();
  });
  connect(table_->selectionModel(), &QItemSelectionModel::selectionChanged, this, [this] {
    const std::vector<int> s = selected();
    note_->setText(s.empty()
                       ? QString()
                       : QString::fromStdString(
                             model_->reading().decisionOf(model_->reportedAt(s.front()).id).note));
  });
  connect(table_->selectionModel(), &QItemSelectionModel::selectionChanged, this,
          [this] { emit selectionChanged(selected()); });
  connect(next, &QPushButton::clicked, this, &FindingsPanel::nextFinding);
  connect(go, &QPushButton::clicked, this, [this] {
    const std::vector<int> s = selected();
    if (!s.empty()) {
      emit goToRequested(s.front());
    }
  });
  connect(table_, &QTableView::doubleClicked, this, [this](const QModelIndex& index) {
    emit goToRequested(proxy_->mapToSource(index).row());
  });
}

void FindingsPanel::setReading(reading::Reading r) {
  model_->setReading(std::move(r));
}

void FindingsPanel::decideSelected(reading::Decision d) {
  std::vector<int> rows = selected();
  if (rows.empty() && table_->currentIndex().isValid()) {
    rows.push_back(proxy_->mapToSource(table_->currentIndex()).row());
  }
  if (rows.empty()) {
    return;
  }
  for (const int row : rows) {
    model_->decide(row, d);
  }
  emit readingChanged();
}

std::string FindingsPanel::addNodule(Finding f) {
  return model_->addNodule(std::move(f));
}

void FindingsPanel::editAxis(int row, bool long_axis, const Vec3& from_lps, const Vec3& to_lps) {
  model_->editAxis(row, long_axis, from_lps, to_lps);
  emit readingChanged();
}

void FindingsPanel::setFindings(std::vector<Finding> findings, const QString& status) {
  model_->setFindings(std::move(findings));
  status_->setText(status);
}

std::vector<int> FindingsPanel::selected() const {
  std::vector<int> rows;
  for (const QModelIndex& i : table_->selectionModel()->selectedRows()) {
    rows.push_back(proxy_->mapToSource(i).row());
  }
  std::sort(rows.begin(), rows.end(), [this](int a, int b) {
    return proxy_->mapFromSource(model_->index(a, 0)).row() <
           proxy_->mapFromSource(model_->index(b, 0)).row();
  });
  return rows;
}

void FindingsPanel::select(const std::vector<int>& indices) {
  QItemSelection sel;
  for (const int i : indices) {
    if (i >= 0 && i < model_->rowCount()) {
      const QModelIndex p = proxy_->mapFromSource(model_->index(i, 0));
      sel.select(p, p);
    }
  }
  table_->selectionModel()->select(sel,
                                   QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
  if (!indices.empty() && indices.front() >= 0 && indices.front() < model_->rowCount()) {
    table_->scrollTo(proxy_->mapFromSource(model_->index(indices.front(), 0)));
  }
}

void FindingsPanel::nextFinding() {
  const int n = model_->rowCount();
  if (n == 0) {
    return;
  }
  const std::vector<int> s = selected();
  int row = 0;  // table row (sorted order)
  if (!s.empty()) {
    row = (proxy_->mapFromSource(model_->index(s.back(), 0)).row() + 1) % n;
  }
  const int source = proxy_->mapToSource(proxy_->index(row, 0)).row();
  select({source});
  emit goToRequested(source);
}

}  // namespace idv::plugin
