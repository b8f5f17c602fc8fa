// The workstation host: a QMainWindow that gives its plugins the open dataset, the shared
// cursor, a tab per main view, docks, menus and a background job runner whose progress and
// Cancel sit in the status bar. File > Open scans a DICOM folder or DICOMDIR in the background,
// asks which series when there are several, and loads it with progress; File > Export writes a
// screenshot of the current view or the whole window (default names carry no patient data);
// File > Open from PACS queries and retrieves (PacsDialog), File > Send folder to PACS stores a
// report back; Help > Plugins lists what loaded and what was refused and why.
#pragma once

#include <QMainWindow>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "idv/dicom/Scanner.h"
#include "idv/plugin/JobRunner.h"
#include "idv/plugin/PluginApi.h"
#include "idv/plugin/PluginRegistry.h"

class QLabel;
class QProgressBar;
class QPushButton;
class QTabWidget;

namespace idv::plugin {

class HostWindow : public QMainWindow, public PluginHost {
  Q_OBJECT

 public:
  explicit HostWindow(QWidget* parent = nullptr);
  ~HostWindow() override;
  HostWindow(const HostWindow&) = delete;
  HostWindow& operator=(const HostWindow&) = delete;

  /// Attaches a plugin (loaded by the registry, or created directly by a test).
  void addPlugin(WorkstationPlugin* plugin);
  /// The registry's records, for Help > Plugins and the start-up message.
  void setPluginRecords(std::vector<PluginRecord> records);
  [[nodiscard]] QString pluginReport() const;

  /// Makes `dataset` the open dataset (the cursor moves to its centre) and tells the plugins.
  void setDataset(std::shared_ptr<const Dataset> dataset);
  /// Scans `path` (folder, DICOMDIR or file) and loads a series, in the background.
  void openPath(const QString& path);
  /// Chooses a series among descriptions (default: a dialog); returns the index or -1.
  void setSeriesChooser(std::function<int(const QStringList&)> chooser) {
    chooser_ = std::move(chooser);
  }

  /// File > Open from PACS: the query dialog (created once, kept with its last node and keys).
  class PacsDialog* pacsDialog();
  /// Where PACS retrievals go: $IDV_PACS_CACHE, else the user's cache folder + /pacs.
  [[nodiscard]] QString pacsCache() const;
  /// C-STOREs the DICOM files of `folder` (a report's SR and SEG, say) to the dialog's node, as
  /// a job; the status says what was sent or why not.
  void sendToPacs(const QString& folder);

  /// Writes the current view (or the whole window) as PNG; false when it cannot be written.
  bool saveScreenshot(const QString& file, bool wholeWindow);
  /// True while a job runs or a plugin's view is still rendering.
  [[nodiscard]] bool busy() const;
  [[nodiscard]] JobRunner& jobs() { return *jobs_; }
  [[nodiscard]] QTabWidget* viewTabs() const { return tabs_; }
  [[nodiscard]] QString statusText() const;

  // PluginHost
  [[nodiscard]] std::shared_ptr<const Dataset> dataset() const override { return dataset_; }
  [[nodiscard]] std::shared_ptr<views::SliceCursor> cursor() override { return cursor_; }
  void cursorMoved(const void* source) override;
  void addView(QWidget* view, const QString& title) override;
  void addDock(QDockWidget* dock) override;
  void addAction(const QString& menu, QAction* action) override;
  void runJob(Job job) override;
  void showStatus(const QString& message) override;

 signals:
  void datasetOpened();
  void sentToPacs(int files);
  void jobFinished(const QString& title, bool ok, const QString& message);

 private:
  QMenu* menu(const QString& title);
  void buildMenus();
  void openDialog(bool dicomdir);
  void chooseAndLoad(const std::shared_ptr<dicom::ScanResult>& scanned, const QString& path);
  void exportDialog(bool wholeWindow);

  std::vector<WorkstationPlugin*> plugins_;
  std::vector<PluginRecord> records_;
  std::shared_ptr<const Dataset> dataset_;
  std::shared_ptr<views::SliceCursor> cursor_;
  JobRunner* jobs_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  QLabel* status_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QPushButton* cancel_ = nullptr;
  std::map<QString, QMenu*> menus_;
  std::function<int(const QStringList&)> chooser_;
  class PacsDialog* pacs_ = nullptr;
  QString jobStatus_;  ///< the status text the running job put up
};

}  // namespace idv::plugin
