#include "idv/plugin/PacsDialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <filesystem>
#include <memory>

#include "idv/core/Errors.h"
#include "idv/dicom/net/PacsRetrieve.h"
#include "idv/plugin/HostWindow.h"

namespace idv::plugin {

namespace net = dicom::net;

namespace {
constexpr int kUidRole = Qt::UserRole;
constexpr int kStudyRole = Qt::UserRole + 1;
}  // namespace

PacsDialog::PacsDialog(HostWindow& host, QWidget* parent) : QDialog(parent), host_(host) {
  setWindowTitle(tr("Open from PACS"));
  setObjectName("pacsDialog");
  QString configError;
  try {
    const std::filesystem::path file = net::PacsConfig::defaultPath();
    if (std::filesystem::exists(file)) {
      config_ = net::PacsConfig::readFile(file);
    }
  } catch (const std::exception& e) {
    config_.reset();
    configError = QString::fromStdString(e.what());  // shown once the status line exists
  }
  auto* form = new QFormLayout;
  nodes_ = new QComboBox;
  nodes_->setObjectName("pacsNodes");
  if (config_) {
    for (const auto& [name, n] : config_->nodes) {
      nodes_->addItem(QString::fromStdString(name + "  (" + n.label() + ")"),
                      QString::fromStdString(name));
    }
  }
  nodes_->addItem(tr("other: type AET@HOST:PORT"), QString());
  typed_ = new QLineEdit;
  typed_->setObjectName("pacsTypedNode");
  typed_->setPlaceholderText("ORTHANC@pacs.example.org:4242");
  ourAet_ = new QLineEdit(QString::fromStdString(config_ ? config_->calling_aet : "IDV"));
  ourAet_->setObjectName("pacsOurAet");
  form->addRow(tr("PACS"), nodes_);
  form->addRow(tr("Node"), typed_);
  form->addRow(tr("Our AE title"), ourAet_);
  patientId_ = new QLineEdit;
  patientId_->setObjectName("pacsPatientId");
  patientName_ = new QLineEdit;
  patientName_->setPlaceholderText("DOE*");
  from_ = new QLineEdit;
  from_->setPlaceholderText("YYYYMMDD");
  to_ = new QLineEdit;
  to_->setPlaceholderText("YYYYMMDD");
  auto* dates = new QHBoxLayout;
  dates->addWidget(from_);
  dates->addWidget(new QLabel(tr("to")));
  dates->addWidget(to_);
  modality_ = new QComboBox;
  modality_->addItems({QString(), "CT", "MR", "SEG", "SR"});
  form->addRow(tr("Patient ID"), patientId_);
  form->addRow(tr("Patient name"), patientName_);
  form->addRow(tr("Study dates"), dates);
  form->addRow(tr("Modality"), modality_);
  auto* searchButton = new QPushButton(tr("Search"));
  searchButton->setObjectName("pacsSearch");
  connect(searchButton, &QPushButton::clicked, this, &PacsDialog::search);
  results_ = new QTreeWidget;
  results_->setObjectName("pacsResults");
  results_->setHeaderLabels(
      {tr("Patient / study / series"), tr("Date"), tr("Modality"), tr("Instances"), tr("UID")});
  results_->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  retrieve_ = new QPushButton(tr("Retrieve and open"));
  retrieve_->setObjectName("pacsRetrieve");
  connect(retrieve_, &QPushButton::clicked, this, &PacsDialog::retrieveSelected);
  connect(results_, &QTreeWidget::itemDoubleClicked, this, [this] { retrieveSelected(); });
  status_ = new QLabel;
  status_->setObjectName("pacsStatus");
  status_->setWordWrap(true);
  status_->setText(configError);
  auto* close = new QDialogButtonBox(QDialogButtonBox::Close);
  connect(close, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(searchButton);
  layout->addWidget(results_, 1);
  layout->addWidget(retrieve_);
  layout->addWidget(status_);
  layout->addWidget(close);
  resize(760, 560);
}

std::optional<net::PacsNode> PacsDialog::node() {
  try {
    const QString name = nodes_->currentData().toString();
    net::PacsNode n = name.isEmpty() || !config_
                          ? net::PacsNode::parse(typed_->text().trimmed().toStdString(),
                                                 ourAet_->text().trimmed().toStdString())
                          : config_->node(name.toStdString());
    net::checkAeTitle(ourAet_->text().trimmed().toStdString(), "our AE title");
    n.calling_aet = ourAet_->text().trimmed().toStdString();
    return n;
  } catch (const std::exception& e) {
    setStatus(QString::fromStdString(e.what()));
    return std::nullopt;
  }
}

void PacsDialog::setNode(const QString& aet_at_host_port, const QString& our_aet) {
  nodes_->setCurrentIndex(nodes_->count() - 1);
  typed_->setText(aet_at_host_port);
  ourAet_->setText(our_aet);
}

void PacsDialog::setPatientId(const QString& id) {
  patientId_->setText(id);
}

void PacsDialog::setStatus(const QString& text) {
  if (status_ != nullptr) {
    status_->setText(text);
  }
}

QString PacsDialog::status() const {
  return status_->text();
}

void PacsDialog::search() {
  const auto n = node();
  if (!n) {
    return;
  }
  net::QueryKeys keys;
  keys.patient_id = patientId_->text().trimmed().toStdString();
  keys.patient_name = patientName_->text().trimmed().toStdString();
  keys.date_from = from_->text().trimmed().toStdString();
  keys.date_to = to_->text().trimmed().toStdString();
  keys.modality = modality_->currentText().toStdString();
  auto found = std::make_shared<std::vector<net::PatientMatch>>();
  setStatus(tr("Searching %1...").arg(QString::fromStdString(n->label())));
  host_.runJob(Job{"Querying " + n->label(),
                   [node = *n, keys, found](ProgressDelegate& progress) {
                     *found = net::find(node, keys, &progress);
                   },
                   [this, found] { showMatches(*found); },
                   [this](const std::string& why) {
                     setStatus(QString::fromStdString(why));
                     emit searched(-1);
                   }});
}

// The items are owned by the tree (their parent), as Qt does it.
// NOLINTBEGIN(clang-analyzer-cplusplus.NewDeleteLeaks)
void PacsDialog::showMatches(const std::vector<net::PatientMatch>& patients) {
  results_->clear();
  int series = 0;
  for (const auto& p : patients) {
    auto* patient =
        new QTreeWidgetItem(results_, {QString::fromStdString(p.name + "  (" + p.id + ")"),
                                       QString::fromStdString(p.birth_date)});
    for (const auto& s : p.studies) {
      auto* study = new QTreeWidgetItem(
          patient, {QString::fromStdString(s.description.empty() ? "study" : s.description),
                    QString::fromStdString(s.date), QString(), QString::number(s.instances),
                    QString::fromStdString(s.uid)});
      study->setData(0, kUidRole, QString::fromStdString(s.uid));
      study->setData(0, kStudyRole, QString::fromStdString(s.uid));
      for (const auto& r : s.series) {
        auto* item = new QTreeWidgetItem(
            study, {QString::fromStdString("#" + std::to_string(r.number) + "  " + r.description),
                    QString(), QString::fromStdString(r.modality), QString::number(r.instances),
                    QString::fromStdString(r.uid)});
        item->setData(0, kUidRole, QString::fromStdString(r.uid));
        item->setData(0, kStudyRole, QString::fromStdString(s.uid));
        ++series;
      }
    }
  }
  results_->expandAll();
  // NOLINTEND(clang-analyzer-cplusplus.NewDeleteLeaks)
  setStatus(tr("%1 patient(s), %2 series").arg(patients.size()).arg(series));
  emit searched(series);
}

int PacsDialog::seriesCount() const {
  int n = 0;
  for (QTreeWidgetItemIterator it(results_); *it != nullptr; ++it) {
    n += (*it)->childCount() == 0 && (*it)->parent() != nullptr &&
                 (*it)->parent()->parent() != nullptr
             ? 1
             : 0;
  }
  return n;
}

bool PacsDialog::select(const QString& uid) {
  for (QTreeWidgetItemIterator it(results_); *it != nullptr; ++it) {
    if ((*it)->data(0, kUidRole).toString() == uid) {
      results_->setCurrentItem(*it);
      return true;
    }
  }
  return false;
}

void PacsDialog::retrieveSelected() {
  const QTreeWidgetItem* item = results_->currentItem();
  if (item == nullptr || item->data(0, kUidRole).toString().isEmpty()) {
    setStatus(tr("Select a study or a series to retrieve"));
    return;
  }
  const auto n = node();
  if (!n) {
    return;
  }
  const bool isSeries = item->parent() != nullptr && item->parent()->parent() != nullptr;
  net::RetrieveRequest request;
  request.study_uid = item->data(0, kStudyRole).toString().toStdString();
  if (isSeries) {
    request.series_uid = item->data(0, kUidRole).toString().toStdString();
  }
  // Under the cache, a folder per study: a study's series open together, nothing else with them.
  const std::filesystem::path cache =
      std::filesystem::path(host_.pacsCache().toStdString()) / request.study_uid;
  auto got = std::make_shared<net::RetrieveResult>();
  setStatus(tr("Retrieving into %1...").arg(host_.pacsCache()));
  host_.runJob(Job{"Retrieving from " + n->label(),
                   [node = *n, request, cache, got](ProgressDelegate& progress) {
                     *got = net::retrieve(node, request, cache, {}, &progress);
                   },
                   [this, got] {
                     if (got->series.empty()) {
                       return;
                     }
                     // One series: open it; a study: its folder, the host asks which series.
                     const QString folder = QString::fromStdString(
                         got->series.size() == 1
                             ? got->series.front().folder.string()
                             : got->series.front().folder.parent_path().string());
                     setStatus(tr("Retrieved %1 instance(s); opening").arg(got->instances));
                     emit retrieved(folder);
                     host_.openPath(folder);
                   },
                   [this](const std::string& why) { setStatus(QString::fromStdString(why)); }});
}

}  // namespace idv::plugin
