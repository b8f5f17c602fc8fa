// The reader's side of the importance-driven plugin: the reading of a series restored and saved
// (decisions.json in the user's data folder), rejected findings out of the focus, nodules added
// by Shift+click (segmented from the click as detection segments its findings), a finding's
// axes redrawn in the axial view, and File > Export report.
#include <QDateTime>
#include <QDir>
#include <QFileDialog>

#include <algorithm>

#include "idv/core/Errors.h"
#include "idv/detection/LungMask.h"
#include "idv/detection/NoduleMeasurements.h"
#include "idv/plugin/ImportancePlugin.h"
#include "idv/reading/ReadingJson.h"
#include "idv/report/ReportExport.h"

namespace idv::plugin {

namespace {

constexpr const char* kLongAxis = "long axis";
constexpr const char* kShortAxis = "short axis";

}  // namespace

std::filesystem::path ImportancePlugin::readingFile() const {
  const std::shared_ptr<const Dataset> d = host_->dataset();
  if (!d || d->series_uid.empty()) {
    return {};
  }
  try {
    return reading::readingFileFor(d->series_uid);
  } catch (const InputError&) {
    return {};  // no data folder (neither XDG_DATA_HOME nor HOME): decisions stay in memory
  }
}

void ImportancePlugin::restoreReading() {
  const std::shared_ptr<const Dataset> d = host_->dataset();
  const std::string uid = d ? d->series_uid : std::string();
  reading::Reading r(uid);
  const std::filesystem::path file = readingFile();
  if (!file.empty() && std::filesystem::exists(file)) {
    try {
      r = reading::loadReading(uid, file.parent_path().parent_path().parent_path());
      r.checkAgainst(uid, findings_->model().findings());
      host_->showStatus(
          tr("Decisions restored from %1").arg(QString::fromStdString(file.string())));
    } catch (const InputError& e) {
      // Kept as it is on disk until the reader decides again; shown, never silently dropped.
      host_->showStatus(tr("Reading file: %1").arg(QString::fromUtf8(e.what())));
      r = reading::Reading(uid);
    }
  }
  const std::vector<Finding> added = r.addedNodules();
  findings_->setReading(std::move(r));
  refreshFindings();
  if (added.empty() || !d || !lungs_) {
    return;
  }
  // The added nodules' regions again (the reading keeps their measurements, not their voxels),
  // so they can be the 3D view's focus as before.
  const std::uint64_t gen = generation_;
  const std::shared_ptr<const CtVolume> ct = d->phases.front();
  const std::shared_ptr<const LabelVolume> lungs = lungs_;
  auto voxels = std::make_shared<std::map<std::string, std::vector<std::int64_t>>>();
  host_->runJob(Job{"Segmenting the added nodules",
                    [ct, lungs, added, voxels](ProgressDelegate&) {
                      for (const Finding& f : added) {
                        try {
                          (*voxels)[f.id] =
                              detection::measureMarkedNodule(*ct, *lungs, f.center_lps).voxels;
                        } catch (const InputError&) {
                          // listed and reported from its stored measurements; no region to show
                        }
                      }
                    },
                    [this, gen, voxels] {
                      if (gen == generation_) {
                        addedVoxels_ = std::move(*voxels);
                        refreshFindings();
                      }
                    },
                    {}});
}

void ImportancePlugin::refreshFindings() {
  const FindingsModel& model = findings_->model();
  std::vector<Finding> all = model.allFindings();
  const std::size_t detected = model.findings().size();
  std::shared_ptr<const LabelVolume> regions = regions_;
  const std::shared_ptr<const Dataset> d = host_->dataset();
  if (all.size() > detected && d) {
    auto painted = std::make_shared<LabelVolume>(d->geometry());
    if (regions_) {
      painted->voxels() = regions_->voxels().clone();
      for (const LabelInfo& info : regions_->labels()) {
        painted->setLabel(info);
      }
    }
    std::uint16_t next = 1;
    for (std::size_t i = 0; i < detected; ++i) {
      next = std::max<std::uint16_t>(next, static_cast<std::uint16_t>(all[i].label + 1));
    }
    auto& voxels = painted->voxels();
    for (std::size_t i = detected; i < all.size(); ++i) {
      all[i].label = next++;
      painted->setLabel({all[i].label, all[i].id, {255, 150, 0}});
      const auto it = addedVoxels_.find(all[i].id);
      if (it == addedVoxels_.end()) {
        continue;
      }
      for (const std::int64_t v : it->second) {
        std::uint16_t& l = voxels.data()[v];
        if (l == 0) {
          l = all[i].label;
        }
      }
    }
    regions = std::move(painted);
  }
  workspace_->setFindings(std::move(all), regions, probability_);
  applyRejections();
  showAxes();
}

void ImportancePlugin::applyRejections() {
  std::vector<int> rejected;
  const std::vector<Finding>& all = workspace_->findings();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (findings_->model().reading().decisionOf(all[i].id).decision ==
        reading::Decision::Rejected) {
      rejected.push_back(static_cast<int>(i));
    }
  }
  workspace_->setRejectedFindings(std::move(rejected));
  // The selection again: a finding rejected leaves the focus, one accepted again returns to it.
  workspace_->setFocusFindings(findings_->selected());
}

void ImportancePlugin::saveReading() {
  const std::filesystem::path file = readingFile();
  if (file.empty()) {
    return;
  }
  try {
    reading::writeReadingFile(file, findings_->model().reading());
  } catch (const InputError& e) {
    host_->showStatus(tr("Decisions not saved: %1").arg(QString::fromUtf8(e.what())));
  }
}

void ImportancePlugin::addNoduleAt(const Vec3& lps) {
  const std::shared_ptr<const Dataset> d = host_->dataset();
  if (!d || d->modality != "CT") {
    const QString why = tr("adding a nodule needs a CT dataset");
    host_->showStatus(tr("No nodule added: %1").arg(why));
    emit noduleNotAdded(why);
    return;
  }
  const std::uint64_t gen = generation_;
  const std::shared_ptr<const CtVolume> ct = d->phases.front();
  auto lungs = std::make_shared<std::shared_ptr<const LabelVolume>>(lungs_);
  auto marked = std::make_shared<detection::MarkedNodule>();
  host_->runJob(Job{"Measuring the marked nodule",
                    [ct, lungs, marked, lps](ProgressDelegate&) {
                      if (!*lungs) {  // not detected yet: the lung mask the segmentation grows in
                        *lungs = std::make_shared<const LabelVolume>(
                            detection::segmentLungs(*ct).labels);
                      }
                      *marked = detection::measureMarkedNodule(*ct, **lungs, lps);
                    },
                    [this, gen, lungs, marked] {
                      if (gen != generation_) {
                        return;
                      }
                      if (!lungs_) {
                        lungs_ = *lungs;
                      }
                      const Finding& f = marked->finding;
                      const std::string id = findings_->addNodule(f);
                      addedVoxels_[id] = std::move(marked->voxels);
                      refreshFindings();
                      saveReading();
                      findings_->select({findings_->model().rowCount() - 1});
                      host_->showStatus(tr("Added nodule %1: %2 x %3 mm, %4 mm3, %5")
                                            .arg(QString::fromStdString(id))
                                            .arg(f.long_axis.length_mm, 0, 'f', 1)
                                            .arg(f.short_axis.length_mm, 0, 'f', 1)
                                            .arg(f.volume_mm3, 0, 'f', 0)
                                            .arg(QString::fromUtf8(toString(f.type).data())));
                      emit noduleAdded(QString::fromStdString(id));
                    },
                    [this, gen](const std::string& why) {
                      if (gen != generation_) {
                        return;
                      }
                      host_->showStatus(tr("No nodule added: %1").arg(QString::fromStdString(why)));
                      emit noduleNotAdded(QString::fromStdString(why));
                    }});
}

void ImportancePlugin::showAxes() {
  const std::vector<int> s = findings_->selected();
  axesRow_ = s.size() == 1 ? s.front() : -1;
  std::vector<views::MeasureLine> lines;
  if (axesRow_ >= 0 && axesRow_ < findings_->model().rowCount()) {
    const Finding f = findings_->model().reportedAt(axesRow_);
    if (f.long_axis.length_mm > 0.0) {
      lines.push_back({f.long_axis.from_lps, f.long_axis.to_lps, {255, 220, 0}, kLongAxis});
    }
    if (f.short_axis.length_mm > 0.0) {
      lines.push_back({f.short_axis.from_lps, f.short_axis.to_lps, {0, 220, 255}, kShortAxis});
    }
  }
  workspace_->slice(views::SliceOrientation::Axial).setMeasureLines(std::move(lines));
}

void ImportancePlugin::axisEdited(int line) {
  const std::vector<views::MeasureLine>& lines =
      workspace_->slice(views::SliceOrientation::Axial).measureLines();
  if (axesRow_ < 0 || line < 0 || static_cast<std::size_t>(line) >= lines.size()) {
    return;
  }
  const views::MeasureLine& l = lines[static_cast<std::size_t>(line)];
  try {
    findings_->editAxis(axesRow_, l.name == kLongAxis, l.from_lps, l.to_lps);
    host_->showStatus(tr("%1 of %2 redrawn: %3 mm")
                          .arg(QString::fromStdString(l.name))
                          .arg(QString::fromStdString(findings_->model().reportedAt(axesRow_).id))
                          .arg(norm(l.to_lps - l.from_lps), 0, 'f', 1));
  } catch (const InputError& e) {
    host_->showStatus(tr("Axis not changed: %1").arg(QString::fromUtf8(e.what())));
    showAxes();  // back to the axes the reading holds
  }
}

void ImportancePlugin::exportReportDialog() {
  const QString parent = QFileDialog::getExistingDirectory(
      workspace_, tr("Export report into"), QDir::homePath(), QFileDialog::ShowDirsOnly);
  if (parent.isEmpty()) {
    return;
  }
  const QString name =
      QStringLiteral("idv-report-") + QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss");
  exportReport(std::filesystem::path(QDir(parent).filePath(name).toStdString()));
}

void ImportancePlugin::exportReport(const std::filesystem::path& folder) {
  const std::shared_ptr<const Dataset> d = host_->dataset();
  QString why;
  if (!d || d->modality != "CT") {
    why = tr("a nodule report needs a CT dataset");
  } else if (!d->source) {
    why = tr("a report references its DICOM series; this dataset was not loaded from DICOM");
  } else if (findings_->model().rowCount() == 0 && !regions_) {
    why = tr("detect nodules (or add them) first");
  }
  if (!why.isEmpty()) {
    host_->showStatus(tr("No report written: %1").arg(why));
    emit reportFailed(why);
    return;
  }
  const std::vector<Finding> detected = findings_->model().findings();
  const reading::Reading reading = findings_->model().reading();
  report::ReportOptions options;
  options.resources = resources_;
  options.lungs = lungs_;  // detection's lung mask: not segmented again
  auto out = std::make_shared<report::ExportedReport>();
  host_->runJob(
      Job{"Writing the report",
          [d, detected, reading, folder, options, out](ProgressDelegate& progress) {
            *out = report::exportReport(*d->source, *d->phases.front(), detected, reading, folder,
                                        options, &progress);
          },
          [this, out] {
            host_->showStatus(
                tr("Report written to %1: %2 nodules, %3 uncertain; Lung-RADS %4 "
                   "(suggested)")
                    .arg(QString::fromStdString(out->folder.string()))
                    .arg(out->reported.size())
                    .arg(out->uncertain.size())
                    .arg(QString::fromUtf8(reading::toString(out->lung_rads.category).data())));
            emit reportExported(QString::fromStdString(out->folder.string()));
          },
          [this](const std::string& message) {
            host_->showStatus(tr("No report written: %1").arg(QString::fromStdString(message)));
            emit reportFailed(QString::fromStdString(message));
          }});
}

}  // namespace idv::plugin
