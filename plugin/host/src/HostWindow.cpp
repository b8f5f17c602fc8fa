#include "idv/plugin/HostWindow.h"

#include <QAction>
#include <QApplication>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTabWidget>
#include <cstdio>

#include "idv/core/Errors.h"
#include "idv/core/StagedPath.h"
#include "idv/dicom/Scanner.h"
#include "idv/dicom/net/PacsStore.h"
#include "idv/plugin/DatasetSources.h"
#include "idv/plugin/PacsDialog.h"

namespace idv::plugin {
namespace {

QString seriesText(const dicom::SeriesInfo& s) {
  const QString desc = s.description.empty() ? QStringLiteral("(no description)")
                                             : QString::fromStdString(s.description);
  return QStringLiteral("%1 series %2: %3, %4 images")
      .arg(QString::fromStdString(s.modality))
      .arg(s.series_number)
      .arg(desc)
      .arg(s.frameCount());
}

}  // namespace

HostWindow::HostWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle("idv workstation");
  setObjectName("hostWindow");
  jobs_ = new JobRunner(this);
  tabs_ = new QTabWidget(this);
  tabs_->setObjectName("viewTabs");
  tabs_->setDocumentMode(true);
  setCentralWidget(tabs_);
  status_ = new QLabel(this);
  status_->setObjectName("statusText");
  progress_ = new QProgressBar(this);
  progress_->setObjectName("jobProgress");
  progress_->setRange(0, 100);
  progress_->setMaximumWidth(220);
  progress_->hide();
  cancel_ = new QPushButton(tr("Cancel"), this);
  cancel_->setObjectName("cancelJob");
  cancel_->hide();
  statusBar()->addWidget(status_, 1);
  statusBar()->addPermanentWidget(progress_);
  statusBar()->addPermanentWidget(cancel_);
  connect(cancel_, &QPushButton::clicked, jobs_, &JobRunner::cancel);
  connect(jobs_, &JobRunner::started, this, [this](const QString& title) {
    jobStatus_ = title + "...";
    status_->setText(jobStatus_);
    progress_->setValue(0);
    progress_->show();
    cancel_->show();
  });
  connect(jobs_, &JobRunner::progress, this, [this](const QString& task, double f) {
    if (!task.isEmpty() && status_->text() == jobStatus_) {
      jobStatus_ = task + "...";
      status_->setText(jobStatus_);
    }
    progress_->setValue(static_cast<int>(100.0 * f));
  });
  connect(jobs_, &JobRunner::finished, this,
          [this](const QString& title, bool ok, const QString& message) {
            progress_->hide();
            cancel_->hide();
            // A job's done() may have put its own message up: keep it.
            if (!ok) {
              status_->setText(title + ": " + message);
            } else if (status_->text() == jobStatus_) {
              status_->setText(title + tr(": done"));
            }
            if (!ok) {
              std::fprintf(stderr, "idv-workstation: %s: %s\n", title.toLocal8Bit().constData(),
                           message.toLocal8Bit().constData());
            }
            emit jobFinished(title, ok, message);
          });
  chooser_ = [this](const QStringList& items) {
    bool ok = false;
    const QString item = QInputDialog::getItem(
        this, tr("Open series"), tr("The folder holds several series:"), items, 0, false, &ok);
    return ok ? static_cast<int>(items.indexOf(item)) : -1;
  };
  buildMenus();
}

HostWindow::~HostWindow() {
  // Stop the jobs before the widgets their callbacks touch are destroyed.
  delete jobs_;
  jobs_ = nullptr;
}

QMenu* HostWindow::menu(const QString& title) {
  const auto it = menus_.find(title);
  if (it != menus_.end()) {
    return it->second;
  }
  QMenu* m = new QMenu(title, this);
  const auto help = menus_.find(tr("&Help"));
  if (help != menus_.end()) {
    menuBar()->insertMenu(help->second->menuAction(), m);
  } else {
    menuBar()->addMenu(m);
  }
  menus_[title] = m;
  return m;
}

void HostWindow::buildMenus() {
  QMenu* file = menu(tr("&File"));
  file->addAction(tr("&Open DICOM folder..."), QKeySequence::Open, this,
                  [this] { openDialog(false); });
  file->addAction(tr("Open DICOM&DIR..."), this, [this] { openDialog(true); });
  file->addAction(tr("Open from &PACS..."), this, [this] {
    pacsDialog()->show();
    pacsDialog()->raise();
  });
  file->addAction(tr("Send folder to PACS..."), this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(
        this, tr("Send the DICOM files of a folder (a report's SR and SEG) to the PACS"));
    if (!dir.isEmpty()) {
      sendToPacs(dir);
    }
  });
  file->addSeparator();
  file->addAction(tr("Open demo: thorax CT"), this, [this] { setDataset(thoraxDemo()); });
  file->addAction(tr("Open demo: breast DCE-MRI"), this, [this] { setDataset(breastDemo()); });
  file->addSeparator();
  file->addAction(tr("&Export view screenshot..."), this, [this] { exportDialog(false); });
  file->addAction(tr("Export &window screenshot..."), this, [this] { exportDialog(true); });
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);
  QMenu* help = menu(tr("&Help"));
  help->addAction(tr("&Plugins..."), this,
                  [this] { QMessageBox::information(this, tr("Plugins"), pluginReport()); });
}

void HostWindow::addPlugin(WorkstationPlugin* plugin) {
  plugins_.push_back(plugin);
  plugin->attach(*this);
  if (dataset_) {
    plugin->datasetChanged();
  }
}

void HostWindow::setPluginRecords(std::vector<PluginRecord> records) {
  records_ = std::move(records);
  int refused = 0;
  for (const PluginRecord& r : records_) {
    if (!r.loaded) {
      ++refused;
      std::fprintf(stderr, "idv-workstation: plugin %s refused: %s\n",
                   r.file.toLocal8Bit().constData(), r.reason.toLocal8Bit().constData());
    }
  }
  if (refused > 0) {
    showStatus(tr("%1 plugin(s) refused: see Help > Plugins").arg(refused));
  } else if (records_.empty()) {
    showStatus(tr("No plugins found: see Help > Plugins"));
  }
}

QString HostWindow::pluginReport() const {
  QString text;
  if (records_.empty()) {
    text = tr("No plugin files were found in the plugin folders.\n");
  }
  for (const PluginRecord& r : records_) {
    text += r.loaded
                ? tr("Loaded: %1 %2 (%3)\n  %4\n").arg(r.name, r.version, r.file, r.description)
                : tr("Refused: %1\n  %2\n").arg(r.file, r.reason);
  }
  return text;
}

void HostWindow::setDataset(std::shared_ptr<const Dataset> dataset) {
  jobs_->cancelAll();  // jobs for the previous dataset are obsolete
  dataset_ = std::move(dataset);
  cursor_ = dataset_ ? std::make_shared<views::SliceCursor>(dataset_->geometry()) : nullptr;
  setWindowTitle(dataset_ ? "idv workstation - " + QString::fromStdString(dataset_->title)
                          : QStringLiteral("idv workstation"));
  for (WorkstationPlugin* p : plugins_) {
    p->datasetChanged();
  }
  if (dataset_ && !dataset_->warnings.empty()) {
    showStatus(QString::fromStdString(dataset_->warnings.front()));
  }
  emit datasetOpened();
}

void HostWindow::openPath(const QString& path) {
  auto scanned = std::make_shared<dicom::ScanResult>();
  const std::filesystem::path p = path.toStdString();
  runJob(Job{"Scanning " + path.toStdString(),
             [p, scanned](ProgressDelegate& progress) { *scanned = dicom::scan(p, {}, &progress); },
             [this, scanned, path] { chooseAndLoad(scanned, path); },
             {}});
}

void HostWindow::chooseAndLoad(const std::shared_ptr<dicom::ScanResult>& scanned,
                               const QString& path) {
  // DCE acquisitions stored as one series per phase come first, as one choice each.
  const auto groups = dicom::findPhaseSeriesGroups(*scanned);
  QStringList items;
  for (const auto& g : groups) {
    items << tr("DCE: %1 phases stored as separate series (%2)")
                 .arg(g.size())
                 .arg(QString::fromStdString(g.front()->modality));
  }
  std::vector<const dicom::SeriesInfo*> series;
  for (const dicom::SeriesInfo* s : scanned->allSeries()) {
    if (!s->stacks.empty() && (s->modality == "CT" || s->modality == "MR")) {
      series.push_back(s);
      items << seriesText(*s);
    }
  }
  if (items.isEmpty()) {
    throw InputError(path.toStdString() + ": no CT or MR image series found (" +
                     std::to_string(scanned->dicom_files) + " DICOM files, " +
                     std::to_string(scanned->non_dicom_skipped) + " other files)");
  }
  const int choice = items.size() == 1 ? 0 : chooser_(items);
  if (choice < 0 || choice >= items.size()) {
    showStatus(tr("Open cancelled"));
    return;
  }
  const auto c = static_cast<std::size_t>(choice);
  const auto group = c < groups.size() ? groups[c] : std::vector<const dicom::SeriesInfo*>{};
  const dicom::SeriesInfo* one = c < groups.size() ? nullptr : series[c - groups.size()];
  auto dataset = std::make_shared<std::shared_ptr<Dataset>>();
  runJob(Job{"Loading series",
             [scanned, dataset, group, one](ProgressDelegate& progress) {
               dicom::LoadedSeries loaded = one != nullptr
                                                ? dicom::loadSeries(*one, 0, {}, &progress)
                                                : dicom::loadPhaseSeries(group, {}, &progress);
               for (const std::string& w : scanned->warnings) {
                 loaded.warnings.push_back(w);
               }
               std::vector<std::string> uids;
               if (one != nullptr) {
                 uids.push_back(one->series_uid);
               }
               for (const dicom::SeriesInfo* g : group) {
                 uids.push_back(g->series_uid);
               }
               *dataset = datasetFromSeries(std::move(loaded));
               attachMask(**dataset, *scanned, uids);  // a SEG or RTSTRUCT of this series
             },
             [this, dataset] { setDataset(*dataset); },
             {}});
}

void HostWindow::openDialog(bool dicomdir) {
  const QString path =
      dicomdir ? QFileDialog::getOpenFileName(this, tr("Open DICOMDIR"), QDir::homePath(),
                                              tr("DICOMDIR (DICOMDIR);;All files (*)"))
               : QFileDialog::getExistingDirectory(this, tr("Open DICOM folder"), QDir::homePath());
  if (!path.isEmpty()) {
    openPath(path);
  }
}

void HostWindow::exportDialog(bool wholeWindow) {
  const QString name = QStringLiteral("idv-%1-%2.png")
                           .arg(wholeWindow ? "window" : "view",
                                QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss"));
  const QString file = QFileDialog::getSaveFileName(
      this, tr("Export screenshot"), QDir::home().filePath(name), tr("PNG images (*.png)"));
  if (!file.isEmpty() && !saveScreenshot(file, wholeWindow)) {
    QMessageBox::warning(this, tr("Export screenshot"), tr("%1: cannot be written").arg(file));
  }
}

bool HostWindow::saveScreenshot(const QString& file, bool wholeWindow) {
  QWidget* target = wholeWindow ? static_cast<QWidget*>(this) : tabs_->currentWidget();
  if (target == nullptr) {
    target = this;
  }
  // Written beside the target and renamed, so a failed write leaves nothing behind.
  try {
    StagedPath staged(file.toStdString());
    if (!target->grab().save(QString::fromStdString(staged.temp().string()), "PNG")) {
      return false;
    }
    staged.commit();
  } catch (const std::exception&) {
    return false;
  }
  showStatus(tr("Wrote %1").arg(file));
  return true;
}

bool HostWindow::busy() const {
  if (jobs_->busy()) {
    return true;
  }
  return std::any_of(plugins_.begin(), plugins_.end(),
                     [](const WorkstationPlugin* p) { return p->busy(); });
}

QString HostWindow::statusText() const {
  return status_->text();
}

void HostWindow::cursorMoved(const void* source) {
  for (WorkstationPlugin* p : plugins_) {
    p->cursorChanged(source);
  }
}

void HostWindow::addView(QWidget* view, const QString& title) {
  tabs_->addTab(view, title);
}

void HostWindow::addDock(QDockWidget* dock) {
  dock->setParent(this);
  addDockWidget(Qt::RightDockWidgetArea, dock);
}

void HostWindow::addAction(const QString& menuTitle, QAction* action) {
  menu(menuTitle)->addAction(action);
  QMainWindow::addAction(action);  // shortcuts work wherever the focus is
}

void HostWindow::runJob(Job job) {
  jobs_->run(std::move(job));
}

void HostWindow::showStatus(const QString& message) {
  status_->setText(message);
}

PacsDialog* HostWindow::pacsDialog() {
  if (pacs_ == nullptr) {
    pacs_ = new PacsDialog(*this, this);
  }
  return pacs_;
}

QString HostWindow::pacsCache() const {
  const QString env = qEnvironmentVariable("IDV_PACS_CACHE");
  if (!env.isEmpty()) {
    return env;
  }
  return QStandardPaths::writableLocation(QStandardPaths::CacheLocation) + "/pacs";
}

void HostWindow::sendToPacs(const QString& folder) {
  const auto node = pacsDialog()->node();
  if (!node) {
    showStatus(tr("Send to PACS: choose the node in File > Open from PACS (%1)")
                   .arg(pacsDialog()->status()));
    pacsDialog()->show();
    return;
  }
  auto sent = std::make_shared<dicom::net::StoreResult>();
  runJob(Job{"Sending to " + node->label(),
             [n = *node, f = folder.toStdString(), sent](ProgressDelegate& progress) {
               *sent = dicom::net::store(n, {f}, &progress);
             },
             [this, sent, label = QString::fromStdString(node->label())] {
               showStatus(tr("Sent %1 file(s) to %2").arg(sent->sent).arg(label));
               emit sentToPacs(sent->sent);
             },
             {}});
}

}  // namespace idv::plugin
