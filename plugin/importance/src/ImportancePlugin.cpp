#include "idv/plugin/ImportancePlugin.h"

#include <QAction>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QMainWindow>

#include <tuple>

#include "idv/breast/SurfaceExport.h"
#include "idv/core/Errors.h"
#include "idv/detection/NoduleDetector.h"
#include "idv/importance/BestView.h"
#include "idv/importance/Renderer.h"
#include "idv/importance/VisibilityBalance.h"
#include "idv/plugin/LesionsPanel.h"

namespace idv::plugin {
namespace {

QDockWidget* dock(const QString& title, const char* name, QWidget* content) {
  auto* d = new QDockWidget(title);
  d->setObjectName(name);
  d->setWidget(content);
  return d;
}

}  // namespace

ImportancePlugin::ImportancePlugin(std::filesystem::path resources, QObject* parent)
    : QObject(parent), resources_(std::move(resources)) {}

void ImportancePlugin::attach(PluginHost& host) {
  host_ = &host;
  workspace_ = new ImportanceWorkspace(resources_);
  findings_ = new FindingsPanel;
  rendering_ = new RenderingPanel;
  dce_ = new DcePanel;
  lesions_ = new LesionsPanel;
  QStringList presets;
  for (const QString& f : QDir(QString::fromStdString((resources_ / "tf").string()))
                              .entryList({"*.json"}, QDir::Files, QDir::Name)) {
    presets << f.chopped(5);
  }
  rendering_->setPresets(presets);
  host.addView(workspace_, tr("Importance-driven"));
  findingsDock_ = dock(tr("Findings"), "findingsDock", findings_);
  host.addDock(findingsDock_);
  host.addDock(dock(tr("Rendering"), "renderingDock", rendering_));
  dceDock_ = dock(tr("DCE-MRI and tumour"), "dceDock", dce_);
  host.addDock(dceDock_);
  lesionsDock_ = dock(tr("Lesions"), "lesionsDock", lesions_);
  host.addDock(lesionsDock_);
  // The Lesions dock shares the DCE dock's place as a tab (both are MR-only; stacked, they
  // would set the window's first layout, and its height, for CT too).
  if (auto* window = qobject_cast<QMainWindow*>(lesionsDock_->parentWidget())) {
    window->tabifyDockWidget(dceDock_, lesionsDock_);
  }
  connect(lesions_, &LesionsPanel::goToRequested, this, &ImportancePlugin::goToLesion);

  auto* detectAction = new QAction(tr("Detect nodules"), workspace_);
  detectAction->setShortcut(QKeySequence(tr("Ctrl+D")));
  connect(detectAction, &QAction::triggered, this, &ImportancePlugin::detect);
  host.addAction(tr("Findings"), detectAction);
  auto* nextAction = new QAction(tr("Next finding"), workspace_);
  nextAction->setShortcut(QKeySequence(Qt::Key_N));
  connect(nextAction, &QAction::triggered, findings_, &FindingsPanel::nextFinding);
  host.addAction(tr("Findings"), nextAction);
  auto* goAction = new QAction(tr("Go to finding"), workspace_);
  goAction->setShortcut(QKeySequence(Qt::Key_G));
  connect(goAction, &QAction::triggered, this, [this] {
    const std::vector<int> s = findings_->selected();
    if (!s.empty()) {
      goToFinding(s.front());
    }
  });
  host.addAction(tr("Findings"), goAction);
  for (const auto& [d, text, key] :
       {std::tuple{reading::Decision::Accepted, tr("Accept finding"), Qt::Key_A},
        std::tuple{reading::Decision::Rejected, tr("Reject finding"), Qt::Key_R},
        std::tuple{reading::Decision::Uncertain, tr("Mark finding uncertain"), Qt::Key_U}}) {
    auto* action = new QAction(text, workspace_);
    action->setShortcut(QKeySequence(key));
    const reading::Decision decision = d;
    connect(action, &QAction::triggered, this,
            [this, decision] { findings_->decideSelected(decision); });
    host.addAction(tr("Findings"), action);
  }

  connect(findings_, &FindingsPanel::selectionChanged, workspace_,
          &ImportanceWorkspace::setFocusFindings);
  connect(findings_, &FindingsPanel::selectionChanged, this, &ImportancePlugin::showAxes);
  connect(workspace_, &ImportanceWorkspace::addNoduleRequested, this,
          &ImportancePlugin::addNoduleAt);
  connect(&workspace_->slice(views::SliceOrientation::Axial),
          &views::SliceViewer::measureLineEdited, this, &ImportancePlugin::axisEdited);
  connect(findings_, &FindingsPanel::goToRequested, this, &ImportancePlugin::goToFinding);
  connect(findings_, &FindingsPanel::readingChanged, this, [this] {
    applyRejections();
    saveReading();
  });
  auto* addAction = new QAction(tr("Add nodule at the cursor (Shift+click in a view)"), workspace_);
  addAction->setShortcut(QKeySequence(Qt::Key_Plus));
  connect(addAction, &QAction::triggered, this, [this] {
    if (host_->cursor()) {
      addNoduleAt(host_->cursor()->position());
    }
  });
  host.addAction(tr("Findings"), addAction);
  auto* reportAction = new QAction(tr("Export &report..."), workspace_);
  reportAction->setShortcut(QKeySequence(tr("Ctrl+R")));
  connect(reportAction, &QAction::triggered, this, &ImportancePlugin::exportReportDialog);
  host.addAction(tr("&File"), reportAction);

  connect(rendering_, &RenderingPanel::settingsChanged, workspace_,
          &ImportanceWorkspace::setSettings);
  connect(rendering_, &RenderingPanel::sliceWindowChanged, workspace_,
          &ImportanceWorkspace::setSliceWindow);
  connect(rendering_, &RenderingPanel::overlayChanged, workspace_,
          &ImportanceWorkspace::setOverlayOpacity);
  connect(rendering_, &RenderingPanel::slabChanged, workspace_, &ImportanceWorkspace::setSlab);
  connect(workspace_, &ImportanceWorkspace::sceneChanged, this, &ImportancePlugin::balanceIfGlobal);
  connect(rendering_, &RenderingPanel::visibilityRequested, this,
          &ImportancePlugin::measureVisibility);
  connect(&workspace_->view3d(), &views::View3D::frameShown, this, [this] {
    rendering_->setFrameQuality(workspace_->view3d().imageDownsample());
    rebalanceIfMoved();
  });
  connect(workspace_, &ImportanceWorkspace::sceneFailed, this,
          [this](const QString& m) { host_->showStatus(tr("3D view: %1").arg(m)); });
  connect(workspace_, &ImportanceWorkspace::cursorMovedHere, this, [this] {
    host_->cursorMoved(this);
    if (!dce_->curveOverMask()) {
      updateCurve();
    }
  });
  connect(dce_, &DcePanel::phaseChanged, workspace_, [this](int p) {
    workspace_->setPhase(static_cast<std::size_t>(p));
    updateSliceDisplay();
  });
  connect(dce_, &DcePanel::sliceDisplayChanged, this, &ImportancePlugin::updateSliceDisplay);
  connect(dce_, &DcePanel::context3dChanged, this, &ImportancePlugin::updateDceContext);
  connect(lesions_, &LesionsPanel::markNippleRequested, this, [this] {
    if (host_->cursor()) {
      markNippleAt(host_->cursor()->position());
    }
  });
  connect(dce_, &DcePanel::curveSourceChanged, this, &ImportancePlugin::updateCurve);
  connect(dce_, &DcePanel::exportStlRequested, this, [this] {
    const QString file = QFileDialog::getSaveFileName(workspace_, tr("Export tumour surface"),
                                                      QDir::home().filePath("tumour-surface.stl"),
                                                      tr("STL meshes (*.stl)"));
    if (!file.isEmpty()) {
      exportSurface(file.toStdString());
    }
  });
}

void ImportancePlugin::datasetChanged() {
  ++generation_;
  regions_.reset();
  probability_.reset();
  lungs_.reset();
  addedVoxels_.clear();
  const std::shared_ptr<const Dataset> d = host_->dataset();
  workspace_->setDataset(d, host_->cursor());
  findings_->setFindings({}, d && d->modality == "CT" ? tr("not yet detected") : tr("(CT only)"));
  const bool mr = d && d->modality == "MR";
  rendering_->setModality(mr ? "MR" : "CT");
  dce_->setDataset(d, workspace_->phase());
  dceDock_->setVisible(mr);
  lesionsDock_->setVisible(mr);
  analysis_.reset();
  dceImages_.reset();
  dceImagesPending_ = false;
  lesions_->clear(mr && d && d->mask ? tr("analysing the study...") : tr("no tumour mask"));
  findingsDock_->setVisible(!mr);
  if (!d) {
    return;
  }
  if (d->modality == "CT" && autoDetect_) {
    detect();
  }
  if (mr) {
    updateCurve();
  }
  if (mr && d->isDce() && d->mask) {
    analyseDceStudy();
  }
}

void ImportancePlugin::turnToBestView(const Vec3& point, std::function<void()> applied) {
  if (!workspace_->scene()) {
    return;
  }
  const importance::Scene scene = *workspace_->scene();
  const std::uint64_t gen = generation_;
  auto camera = std::make_shared<importance::Camera>();
  host_->runJob(Job{"Finding the best view",
                    [scene, point, camera](ProgressDelegate&) {
                      importance::BestViewOptions o;
                      o.size = 64;
                      *camera = importance::bestView(scene, point, o).camera;
                    },
                    [this, gen, camera, applied = std::move(applied)] {
                      if (gen == generation_) {
                        workspace_->view3d().setCamera(*camera);
                        applied();
                      }
                    },
                    {}});
}

void ImportancePlugin::cursorChanged(const void* source) {
  if (source != this) {
    workspace_->cursorChanged();
    if (dce_ && !dce_->curveOverMask()) {
      updateCurve();
    }
  }
}

bool ImportancePlugin::busy() const {
  if (!workspace_ || !workspace_->scene()) {
    return false;
  }
  return !workspace_->view3d().showsFinalFrame();
}

void ImportancePlugin::detect() {
  const std::shared_ptr<const Dataset> d = host_->dataset();
  if (!d || d->modality != "CT") {
    host_->showStatus(tr("Nodule detection needs a CT dataset"));
    return;
  }
  const std::uint64_t gen = generation_;
  auto result = std::make_shared<detection::DetectionResult>();
  const std::filesystem::path model = resources_ / "detection" / "nodule-model.json";
  findings_->setFindings({}, tr("detecting..."));
  host_->runJob(
      Job{"Detecting nodules",
          [d, result, model](ProgressDelegate& progress) {
            detection::DetectionOptions options;
            options.model = detection::NoduleModel::readFile(model);
            options.probability_volume = true;
            *result = detection::detectNodules(*d->phases.front(), options, &progress);
          },
          [this, gen, result] {
            if (gen != generation_) {
              return;  // the dataset changed while detecting
            }
            regions_ = std::make_shared<const LabelVolume>(std::move(result->regions));
            probability_ = std::make_shared<const FloatVolume>(std::move(result->probability));
            lungs_ = std::make_shared<const LabelVolume>(std::move(result->lungs.labels));
            addedVoxels_.clear();
            findings_->setFindings(result->findings,
                                   tr("%1 findings (p >= 0.25)").arg(result->findings.size()));
            restoreReading();  // the workspace gets the detected and the added findings
            if (!result->findings.empty()) {
              findings_->select({0});
              goToFinding(0);
            }
            emit detectionFinished(static_cast<int>(result->findings.size()));
          },
          [this](const std::string& why) {
            findings_->setFindings({}, tr("detection: %1").arg(QString::fromStdString(why)));
          }});
}

void ImportancePlugin::goToFinding(int index) {
  const std::vector<Finding>& all = workspace_->findings();
  if (index < 0 || static_cast<std::size_t>(index) >= all.size()) {
    return;
  }
  const Finding f = all[static_cast<std::size_t>(index)];
  workspace_->moveCursorTo(findingViewPoint(findings_->model().reportedAt(index)));
  host_->cursorMoved(this);
  const std::vector<int> focus = workspace_->focusFindings();
  if (std::find(focus.begin(), focus.end(), index) == focus.end()) {
    findings_->select({index});  // makes it the focus, rebuilding the scene
  }
  turnToBestView(f.center_lps, [this, index] { emit bestViewApplied(index); });
}

namespace {

bool sameView(const importance::Camera& a, const importance::Camera& b) {
  return norm(a.position - b.position) < 1e-6 && norm(a.focal_point - b.focal_point) < 1e-6 &&
         norm(a.view_up - b.view_up) < 1e-9 && a.parallel == b.parallel &&
         a.parallel_scale_mm == b.parallel_scale_mm && a.view_angle_deg == b.view_angle_deg;
}

QString balanceText(const importance::BalanceReport& r) {
  if (!r.converged) {
    return QObject::tr(
               "Visibility not balanced for this view: %1 (residual %2 after %3 "
               "renders, %4 start)")
        .arg(QString::fromStdString(r.stop_reason))
        .arg(r.residual, 0, 'f', 3)
        .arg(r.iterations)
        .arg(r.warm_start ? QObject::tr("warm") : QObject::tr("cold"));
  }
  return QObject::tr(
             "Visibility balanced for this view: residual %1 (epsilon %2) after %3 "
             "renders, %4 start")
      .arg(r.residual, 0, 'f', 3)
      .arg(r.epsilon, 0, 'g', 2)
      .arg(r.iterations)
      .arg(r.warm_start ? QObject::tr("warm") : QObject::tr("cold"));
}

}  // namespace

void ImportancePlugin::balanceIfGlobal() {
  balance_ = {};
  balancedCamera_.reset();
  const auto& scene = workspace_->scene();
  if (!scene || scene->compositing != importance::Compositing::VPImCGlobal) {
    rendering_->setBalanceStatus({});
    return;
  }
  rebalance(false);
}

void ImportancePlugin::rebalanceIfMoved() {
  const auto& scene = workspace_->scene();
  if (balancing_ || !balancedCamera_ || !scene ||
      scene->compositing != importance::Compositing::VPImCGlobal ||
      !workspace_->view3d().showsFinalImage() ||
      sameView(*balancedCamera_, workspace_->view3d().camera())) {
    return;
  }
  rebalance(true);  // visibility depends on the view: balance again, from the last scales
}

void ImportancePlugin::rebalance(bool warm) {
  importance::Scene s = *workspace_->scene();
  const importance::Camera camera = workspace_->view3d().camera();
  auto previous = std::make_shared<importance::BalanceReport>(balance_);
  auto report = std::make_shared<importance::BalanceReport>();
  const std::uint64_t gen = generation_;
  const std::size_t objects = s.objects.size();
  balancing_ = true;
  rendering_->setBalanceStatus(tr("Balancing visibility for this view..."));
  host_->runJob(Job{"Balancing visibility (global VPImC)",
                    [s = std::move(s), camera, previous, report, warm](ProgressDelegate&) {
                      importance::Renderer r(s);
                      *report = importance::balanceVisibility(r, &camera, 2,
                                                              warm ? previous.get() : nullptr);
                    },
                    [this, gen, camera, report, objects] {
                      balancing_ = false;
                      const auto& now = workspace_->scene();
                      if (gen != generation_ || !now ||
                          now->compositing != importance::Compositing::VPImCGlobal ||
                          now->objects.size() != objects || report->scales.size() != objects) {
                        return;  // the scene changed meanwhile
                      }
                      balance_ = *report;
                      balancedCamera_ = camera;
                      rendering_->setBalanceStatus(balanceText(balance_));
                      workspace_->view3d().setOpacityScales(balance_.scales);
                      rebalanceIfMoved();  // the camera moved while this view was balanced
                    },
                    [this](const std::string&) { balancing_ = false; }});
}

void ImportancePlugin::measureVisibility() {
  const auto& current = workspace_->scene();
  if (!current) {
    return;
  }
  importance::Scene s = *current;
  s.effects.visibility = true;
  const importance::Camera camera = workspace_->view3d().camera();
  const std::vector<double> scales = balance_.scales;  // global VPImC: the balanced opacities
  auto objects = std::make_shared<std::vector<importance::ObjectVisibility>>();
  const std::uint64_t gen = generation_;
  host_->runJob(Job{"Measuring visibility",
                    [s = std::move(s), camera, scales, objects](ProgressDelegate&) {
                      importance::Renderer r(s);
                      if (scales.size() == s.objects.size()) {
                        r.setOpacityScales(scales);
                      }
                      importance::RenderStats st;
                      r.render(&camera, &st, {.downsample = 2});
                      *objects = st.objects;
                    },
                    [this, gen, objects] {
                      if (gen == generation_) {
                        rendering_->setVisibility(*objects);
                      }
                    },
                    {}});
}

void ImportancePlugin::updateCurve() {
  const std::shared_ptr<const Dataset> d = host_->dataset();
  if (!d || !d->isDce()) {
    return;
  }
  if (dce_->curveOverMask()) {
    const int lesion = lesions_->selectedLesion();
    if (analysis_ && lesion >= 0) {
      dce_->showLesion(analysis_->lesions[static_cast<std::size_t>(lesion)],
                       analysis_->dce.times_s);
    }
  } else {
    // The workspace's phases: motion-corrected once the analysis has them.
    dce_->showCurve(curveAtVoxel(*workspace_->dataset(), host_->cursor()->voxel()),
                    tr("At the cursor"));
  }
}

void ImportancePlugin::exportSurface(const std::filesystem::path& file) {
  const std::shared_ptr<const Dataset> d = host_->dataset();
  if (!d || !d->mask) {
    host_->showStatus(tr("No mask to export"));
    return;
  }
  auto stats = std::make_shared<breast::SurfaceStats>();
  host_->runJob(Job{
      "Exporting the tumour surface",
      [d, file, stats](ProgressDelegate&) { *stats = breast::exportSurfaceStl(*d->mask, 0, file); },
      [this, file, stats] {
        host_->showStatus(tr("Wrote %1: %2 triangles, %3 mL")
                              .arg(QString::fromStdString(file.string()))
                              .arg(stats->triangles)
                              .arg(stats->enclosed_volume_mm3 / 1000.0, 0, 'f', 2));
        emit surfaceExported(QString::fromStdString(file.string()));
      },
      [this, file](const std::string& why) { host_->showStatus(QString::fromStdString(why)); }});
}

}  // namespace idv::plugin
