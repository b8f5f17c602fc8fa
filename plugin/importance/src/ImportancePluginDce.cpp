// The importance-driven plugin's breast DCE side: the study's analysis (a host job: motion
// correction, lesions, measurements, kinetics), the slice viewers' subtraction and kinetic map,
// the 3D view's DCE context, going to a lesion and the reader's nipple mark.
#include <algorithm>

#include "idv/breast/Subtraction.h"
#include "idv/core/Errors.h"
#include "idv/plugin/ImportancePlugin.h"

namespace idv::plugin {

void ImportancePlugin::analyseDceStudy() {
  // Lesions, their measurements and kinetics on motion-corrected phases; the first lesion is
  // focused when they arrive. Cancel (the status bar) stops it between registration iterations.
  const std::shared_ptr<const Dataset> d = host_->dataset();
  const std::uint64_t gen = generation_;
  auto analysis = std::make_shared<breast::DceAnalysis>();
  host_->runJob(Job{"Analysing the DCE study",
                    [d, analysis](ProgressDelegate& progress) {
                      breast::DceSeries series{d->phases, d->phase_times_s};
                      *analysis = breast::analyseDce(series, d->mask.get(), {}, &progress);
                    },
                    [this, gen, analysis] {
                      if (gen != generation_) {
                        return;
                      }
                      analysis_ = analysis;
                      // The views, the subtraction and the kinetic map from the corrected
                      // phases from now on.
                      if (!analysis->motion.empty()) {
                        workspace_->setPhases(analysis->dce.phases);
                      }
                      dceImages_.reset();
                      ++dceSeriesVersion_;
                      updateSliceDisplay();
                      updateDceContext();
                      lesions_->setLesions(analysis->lesions, lesionsStatus());
                      if (!analysis->lesions.empty()) {
                        goToLesion(0);
                      }
                      emit measuresShown();
                    },
                    [this, gen](const std::string& why) {
                      if (gen == generation_) {
                        lesions_->clear(tr("analysis: %1").arg(QString::fromStdString(why)));
                      }
                    }});
}

QString ImportancePlugin::lesionsStatus() const {
  if (!analysis_) {
    return {};
  }
  QString status = tr("%n lesion(s)", "", static_cast<int>(analysis_->lesions.size()));
  if (!analysis_->motion.empty()) {
    double moved = 0.0;
    for (const breast::PhaseAlignment& a : analysis_->motion) {
      moved = std::max(moved, a.max_displacement_mm);
    }
    status += tr(", phases motion-corrected (up to %1 mm)").arg(moved, 0, 'f', 1);
  }
  for (const auto& [marked, side] : {std::pair{analysis_->anatomy.nipple_right_marked, "right"},
                                     std::pair{analysis_->anatomy.nipple_left_marked, "left"}}) {
    if (marked) {
      status += tr(", %1 nipple marked").arg(QString::fromLatin1(side));
    }
  }
  return status;
}

breast::DceSeries ImportancePlugin::dceSeries() const {
  // The motion-corrected phases once the analysis has them, the acquired ones before.
  if (analysis_) {
    return analysis_->dce;
  }
  const std::shared_ptr<const Dataset> d = host_->dataset();
  return breast::DceSeries{d->phases, d->phase_times_s};
}

void ImportancePlugin::requestDceImages() {
  if (dceImagesPending_) {
    return;
  }
  dceImagesPending_ = true;
  const std::uint64_t gen = generation_;
  const std::uint64_t version = dceSeriesVersion_;
  auto images = std::make_shared<DceImages>();
  host_->runJob(Job{
      "Subtraction and kinetic map",
      [series = dceSeries(), images](ProgressDelegate&) { *images = dceImages(series); },
      [this, gen, version, images] {
        if (gen != generation_) {
          return;
        }
        dceImagesPending_ = false;
        if (version != dceSeriesVersion_) {  // the analysis ended meanwhile
          requestDceImages();
          return;
        }
        dceImages_ = images;
        updateSliceDisplay();
        updateDceContext();
        emit dceImagesReady();
      },
      [this, gen](const std::string& why) {
        if (gen == generation_) {
          dceImagesPending_ = false;
          host_->showStatus(tr("subtraction and kinetic map: %1").arg(QString::fromStdString(why)));
        }
      }});
}

void ImportancePlugin::updateSliceDisplay() {
  const std::shared_ptr<const Dataset> d = host_->dataset();
  if (!d || !d->isDce()) {
    return;
  }
  const std::size_t phase = workspace_->phase();
  std::shared_ptr<const CtVolume> image;
  if (dce_->showSubtraction() && phase > 0) {
    const FloatVolume sub = breast::subtraction(dceSeries(), phase);
    auto v = std::make_shared<CtVolume>(sub.geometry());
    std::transform(sub.voxels().begin(), sub.voxels().end(), v->voxels().begin(), [](float x) {
      return static_cast<std::int16_t>(std::clamp(x, -32768.0F, 32767.0F));
    });
    image = std::move(v);
  }
  workspace_->setSliceImage(image);
  std::shared_ptr<const LabelVolume> labels;
  if (dce_->showKineticMap() && d->phases.size() >= 3) {
    if (dceImages_) {
      labels = dceImages_->kinetic_map;
    } else {
      requestDceImages();  // shown when it is ready (computed off the UI thread)
    }
  }
  workspace_->setSliceLabels(labels);
}

void ImportancePlugin::updateDceContext() {
  const std::shared_ptr<const Dataset> d = host_->dataset();
  if (!d || !d->isDce()) {
    return;
  }
  const DceContextKind kind = dce_->context3d();
  if (kind == DceContextKind::Phase) {
    if (workspace_->dceContext().kind != DceContextKind::Phase) {
      workspace_->setDceContext({});
    }
    return;
  }
  if (!dceImages_) {
    requestDceImages();  // the 3D view keeps its context until the images are ready
    return;
  }
  if (workspace_->dceContext().kind != kind || workspace_->dceContext().images != dceImages_) {
    workspace_->setDceContext({kind, dceImages_});
  }
}

void ImportancePlugin::goToLesion(int index) {
  if (!analysis_ || index < 0 || static_cast<std::size_t>(index) >= analysis_->lesions.size()) {
    return;
  }
  const breast::LesionReport& l = analysis_->lesions[static_cast<std::size_t>(index)];
  lesions_->selectLesion(index);
  dce_->showLesion(l, analysis_->dce.times_s);
  workspace_->moveCursorTo(l.measures.center_lps);
  host_->cursorMoved(this);
  if (!dce_->curveOverMask()) {
    updateCurve();
  }
  turnToBestView(l.measures.center_lps, [this, index] { emit lesionViewApplied(index); });
}

bool ImportancePlugin::markNippleAt(const Vec3& lps) {
  if (!analysis_) {
    return false;
  }
  try {
    (void)breast::markNipple(*analysis_, lps);  // leaves the analysis as it was when it throws
  } catch (const InputError& e) {
    lesions_->setStatus(QString::fromStdString(e.what()));
    return false;
  }
  const int selected = lesions_->selectedLesion();
  lesions_->setLesions(analysis_->lesions, lesionsStatus());
  if (selected >= 0) {
    lesions_->selectLesion(selected);
    dce_->showLesion(analysis_->lesions[static_cast<std::size_t>(selected)],
                     analysis_->dce.times_s);
  }
  return true;
}

}  // namespace idv::plugin
