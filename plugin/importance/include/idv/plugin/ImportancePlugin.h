// The importance-driven plugin: the 2x2 workspace (3D importance-driven view and the three
// slice viewers), the findings, rendering and DCE panels as docks, and the Findings menu. It
// runs nodule detection on a CT dataset in the host's job runner (findings -> table -> first
// finding focused), "go to finding" (cursor there, 3D view turned to the best view), global
// VPImC balancing, tumour measurements and the STL export. The reader's side
// (ImportancePluginReading.cpp): decisions kept per series, nodules added by Shift+click in any
// view (segmented from the click), a finding's axes redrawn by dragging their endpoints in the
// axial view, and File > Export report (SR, SEG, HTML; report/ReportExport.h). The breast DCE
// side (ImportancePluginDce.cpp): the study's analysis, subtraction and kinetic map (host jobs),
// the 3D view's DCE context, lesions and the reader's nipple mark. Results of a job started for
// an older dataset are dropped.
#pragma once

#include <QObject>
#include <QPointer>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "idv/breast/DceAnalysis.h"
#include "idv/importance/VisibilityBalance.h"
#include "idv/plugin/DcePanel.h"
#include "idv/plugin/FindingsPanel.h"
#include "idv/plugin/ImportanceWorkspace.h"
#include "idv/plugin/LesionsPanel.h"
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
  /// Cursor to the finding (its centre, on the axial slice of its long axis) and the 3D view to
  /// its best view (a host job).
  void goToFinding(int index);
  /// Segments and measures a nodule the reader marked at `lps` (mm) and adds it to the reading
  /// (a host job; noduleAdded or noduleNotAdded when done).
  void addNoduleAt(const idv::Vec3& lps);
  /// Writes the report of the reading into `folder` (a new folder; a host job; reportExported
  /// or reportFailed when done). Needs a CT loaded from DICOM.
  void exportReport(const std::filesystem::path& folder);
  /// Breast DCE: cursor to the lesion's centre, its curve and measurements in the DCE panel, and
  /// the 3D view to its best view (a host job). `index` into the analysis' lesions.
  void goToLesion(int index);
  /// Breast DCE: takes `lps` (mm) as the nipple of its breast (snapped to the skin within 10 mm)
  /// and measures the lesions again; false, with the reason in the Lesions dock, when the point
  /// is off the skin or no analysis is there yet.
  bool markNippleAt(const idv::Vec3& lps);
  /// Writes the mask's surface (the tumour) as STL (a host job).
  void exportSurface(const std::filesystem::path& file);
  /// Detect as soon as a CT dataset arrives (default on).
  void setAutoDetect(bool on) { autoDetect_ = on; }

  [[nodiscard]] ImportanceWorkspace* workspace() const { return workspace_; }
  [[nodiscard]] FindingsPanel* findingsPanel() const { return findings_; }
  [[nodiscard]] RenderingPanel* renderingPanel() const { return rendering_; }
  /// The last global VPImC balance of the 3D view (empty unless that mode is on).
  [[nodiscard]] const importance::BalanceReport& lastBalance() const { return balance_; }
  [[nodiscard]] DcePanel* dcePanel() const { return dce_; }
  [[nodiscard]] LesionsPanel* lesionsPanel() const { return lesions_; }
  /// The open DCE study's analysis (null until its job has finished).
  [[nodiscard]] std::shared_ptr<const breast::DceAnalysis> dceAnalysis() const { return analysis_; }

 signals:
  void detectionFinished(int findings);
  void bestViewApplied(int finding);
  void measuresShown();
  void lesionViewApplied(int lesion);
  /// The subtraction and kinetic map of the study's current phases are ready.
  void dceImagesReady();
  void surfaceExported(const QString& file);
  void noduleAdded(const QString& id);
  void noduleNotAdded(const QString& why);
  void reportExported(const QString& folder);
  void reportFailed(const QString& why);

 private:
  void restoreReading();
  void saveReading();
  void applyRejections();
  /// The workspace's findings: the detected ones, then the added nodules (their regions painted
  /// into a copy of the detected regions under labels of their own).
  void refreshFindings();
  /// The selected finding's axes on the axial view (one finding selected; none otherwise).
  void showAxes();
  void axisEdited(int line);
  void exportReportDialog();

  void updateCurve();
  void analyseDceStudy();
  [[nodiscard]] QString lesionsStatus() const;
  /// The study's phases: motion-corrected once analysed, as acquired before.
  [[nodiscard]] breast::DceSeries dceSeries() const;
  /// Computes the subtraction and kinetic map of dceSeries() in a host job (once at a time).
  void requestDceImages();
  /// Slice viewers: the phase or its subtraction, with or without the kinetic map (DCE dock).
  void updateSliceDisplay();
  /// The 3D view's context as the DCE dock chose it (its images requested when missing).
  void updateDceContext();
  /// Global VPImC: balances the visibility for the current view when the scene changes, and
  /// again (warm-started from the last scales) when the camera has settled on a new view.
  void balanceIfGlobal();
  void rebalanceIfMoved();
  void rebalance(bool warm);
  /// Renders the current view with the visibility pass (a host job) into the Rendering panel.
  void measureVisibility();
  /// Turns the 3D view to its best view of `point` (LPS mm; a host job), then calls `applied`;
  /// dropped when the dataset changed meanwhile.
  void turnToBestView(const Vec3& point, std::function<void()> applied);

  std::filesystem::path resources_;
  PluginHost* host_ = nullptr;
  QPointer<ImportanceWorkspace> workspace_;
  QPointer<FindingsPanel> findings_;
  QPointer<RenderingPanel> rendering_;
  QPointer<DcePanel> dce_;
  QPointer<QDockWidget> findingsDock_;
  QPointer<QDockWidget> dceDock_;
  QPointer<LesionsPanel> lesions_;
  QPointer<QDockWidget> lesionsDock_;
  std::shared_ptr<breast::DceAnalysis> analysis_;  ///< changed in place on the UI thread only
  std::shared_ptr<const DceImages> dceImages_;     ///< of dceSeries(), once computed
  bool dceImagesPending_ = false;
  std::uint64_t dceSeriesVersion_ = 0;              ///< increments when the corrected phases arrive
  std::shared_ptr<const LabelVolume> regions_;      ///< the detected findings' regions
  std::shared_ptr<const FloatVolume> probability_;  ///< nodule probability
  std::shared_ptr<const LabelVolume> lungs_;        ///< lung mask (from detection, or for a click)
  std::map<std::string, std::vector<std::int64_t>> addedVoxels_;  ///< added nodule id -> region
  int axesRow_ = -1;              ///< the finding whose axes the axial view shows
  std::uint64_t generation_ = 0;  ///< increments with every dataset
  bool autoDetect_ = true;
  importance::BalanceReport balance_;                 ///< the last global VPImC balance
  std::optional<importance::Camera> balancedCamera_;  ///< the view it was balanced for
  bool balancing_ = false;
};

}  // namespace idv::plugin
