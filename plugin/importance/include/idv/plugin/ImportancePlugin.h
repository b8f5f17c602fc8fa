// The importance-driven plugin: the 2x2 workspace (3D importance-driven view and the three
// slice viewers), the findings, rendering and DCE panels as docks, and the Findings menu. It
// runs nodule detection on a CT dataset in the host's job runner (findings -> table -> first
// finding focused), "go to finding" (cursor there, 3D view turned to the best view), global
// VPImC balancing, tumour measurements and the STL export. Results of a job started for an
// older dataset are dropped.
#pragma once

#include <QObject>
#include <QPointer>
#include <filesystem>

#include "idv/plugin/DcePanel.h"
#include "idv/plugin/FindingsPanel.h"
#include "idv/plugin/ImportanceWorkspace.h"
#include "idv/plugin/PluginApi.h"
#include "idv/plugin/RenderingPanel.h"

class QDockWidget;

namespace idv::plugin {

class ImportancePlugin : public QObject, public WorkstationPlugin {
  Q_OBJECT
  Q_INTERFACES(idv::plugin::WorkstationPlugin)

 public:
  explicit ImportancePlugin(std::filesystem::path resources, QObject* parent = nullptr);

  void attach(PluginHost& host) override;
  void datasetChanged() override;
  void cursorChanged(const void* source) override;
  /// True until the 3D view shows the full-quality frame of its current camera.
  [[nodiscard]] bool busy() const override;

  /// Runs detection on the open CT dataset (a host job).
  void detect();
  /// Where this dataset's decisions are kept (empty for data with no series UID).
  [[nodiscard]] std::filesystem::path readingFile() const;
  /// Cursor to the finding's centre and the 3D view to its best view (a host job).
  void goToFinding(int index);
  /// Writes the mask's surface (the tumour) as STL (a host job).
  void exportSurface(const std::filesystem::path& file);
  /// Detect as soon as a CT dataset arrives (default on).
  void setAutoDetect(bool on) { autoDetect_ = on; }

  [[nodiscard]] ImportanceWorkspace* workspace() const { return workspace_; }
  [[nodiscard]] FindingsPanel* findingsPanel() const { return findings_; }
  [[nodiscard]] RenderingPanel* renderingPanel() const { return rendering_; }
  [[nodiscard]] DcePanel* dcePanel() const { return dce_; }

 signals:
  void detectionFinished(int findings);
  void bestViewApplied(int finding);
  void measuresShown();
  void surfaceExported(const QString& file);

 private:
  void restoreReading();
  void saveReading();
  void applyRejections();

  void updateCurve();
  void balanceIfGlobal();

  std::filesystem::path resources_;
  PluginHost* host_ = nullptr;
  QPointer<ImportanceWorkspace> workspace_;
  QPointer<FindingsPanel> findings_;
  QPointer<RenderingPanel> rendering_;
  QPointer<DcePanel> dce_;
  QPointer<QDockWidget> findingsDock_;
  QPointer<QDockWidget> dceDock_;
  std::uint64_t generation_ = 0;  ///< increments with every dataset
  bool autoDetect_ = true;
};

}  // namespace idv::plugin
