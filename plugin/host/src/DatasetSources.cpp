#include "idv/plugin/DatasetSources.h"

#include <algorithm>
#include <cmath>

#include "idv/breast/DceSeries.h"
#include "idv/core/Errors.h"
#include "idv/dicom/MaskReader.h"
#include "idv/phantoms/BreastPhantom.h"
#include "idv/phantoms/ThoraxPhantom.h"

namespace idv::plugin {
namespace {

std::string sizeText(const Geometry& g) {
  return std::to_string(g.size().x) + "x" + std::to_string(g.size().y) + "x" +
         std::to_string(g.size().z);
}

}  // namespace

std::shared_ptr<Dataset> datasetFromSeries(dicom::LoadedSeries series) {
  if (series.modality != "CT" && series.modality != "MR") {
    throw InputError("workstation: series " + series.series_uid + " is " + series.modality +
                     "; the workstation opens CT and MR series");
  }
  auto d = std::make_shared<Dataset>();
  d->modality = series.modality;
  d->series_uid = series.series_uid;
  d->phase_times_s = series.phase_times_s;
  d->warnings = series.warnings;
  if (series.isFloat()) {
    std::size_t clamped = 0;
    for (const Volume<float>& f : series.float_phases) {
      auto v = std::make_shared<CtVolume>(f.geometry());
      auto out = v->voxels().begin();
      for (const float x : f.voxels()) {
        const double r = std::round(static_cast<double>(x));
        const double c = std::clamp(r, -32768.0, 32767.0);
        clamped += c != r ? 1 : 0;
        *out++ = static_cast<std::int16_t>(c);
      }
      d->phases.push_back(std::move(v));
    }
    d->warnings.push_back(
        "values rounded to integers for display" +
        (clamped > 0 ? "; " + std::to_string(clamped) + " clamped to int16" : std::string()));
  } else {
    for (Volume<std::int16_t>& v : series.int16_phases) {
      d->phases.push_back(std::make_shared<const CtVolume>(std::move(v)));
    }
  }
  if (d->phases.empty()) {
    throw InputError("workstation: series " + series.series_uid + " has no image data");
  }
  d->phase_times_s.resize(d->phases.size(), 0.0);
  d->title = series.modality + " " + (series.description.empty() ? "series" : series.description) +
             " " + sizeText(d->geometry()) +
             (d->phases.size() > 1 ? ", " + std::to_string(d->phases.size()) + " phases" : "");
  // Identity and files kept for exports; the voxels now live in the phases only.
  series.int16_phases.clear();
  series.float_phases.clear();
  d->source = std::make_shared<const dicom::LoadedSeries>(std::move(series));
  return d;
}

bool attachMask(Dataset& dataset, const dicom::ScanResult& scan,
                const std::vector<std::string>& series_uids) {
  std::optional<dicom::LoadedMask> m =
      dicom::findMaskFor(scan, dataset.geometry(), series_uids, dataset.warnings);
  if (!m) {
    return false;
  }
  dataset.mask = std::make_shared<const LabelVolume>(std::move(m->labels));
  dataset.mask_name = m->modality;
  for (std::string& w : m->warnings) {
    dataset.warnings.push_back(std::move(w));
  }
  return true;
}

phantoms::ThoraxSpec thoraxDemoSpec(std::uint64_t seed) {
  phantoms::ThoraxSpec spec;
  spec.size = {256, 256, 80};
  spec.spacing_mm = {1.4, 1.4, 4.0};
  spec.seed = seed;
  spec.effects = phantoms::EffectSpec::parse("noise,pve");
  return spec;
}

std::shared_ptr<Dataset> thoraxDemo(std::uint64_t seed) {
  phantoms::ThoraxPhantom p = phantoms::makeThorax(thoraxDemoSpec(seed));
  auto d = std::make_shared<Dataset>();
  d->modality = "CT";
  d->phases.push_back(std::make_shared<const CtVolume>(std::move(p.hu)));
  d->phase_times_s = {0.0};
  d->title = "CT thorax phantom " + sizeText(d->geometry());
  return d;
}

std::shared_ptr<Dataset> breastDemo(std::uint64_t seed) {
  phantoms::BreastDceSpec spec;
  spec.seed = seed;
  spec.effects = phantoms::EffectSpec::parse("noise");
  phantoms::BreastPhantom p = phantoms::makeBreastDce(spec);
  auto d = std::make_shared<Dataset>();
  d->modality = "MR";
  breast::DceSeries series = breast::DceSeries::fromMr(p.dce);
  d->phases = std::move(series.phases);
  d->phase_times_s = std::move(series.times_s);
  d->mask = std::make_shared<const LabelVolume>(std::move(p.tumours));
  d->mask_name = "tumour";
  d->title = "MR breast DCE phantom " + sizeText(d->geometry()) + ", " +
             std::to_string(d->phases.size()) + " phases";
  return d;
}

}  // namespace idv::plugin
