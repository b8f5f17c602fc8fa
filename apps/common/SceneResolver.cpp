#include "SceneResolver.h"

#include "idv/core/ResourceDir.h"

#include "idv/core/FindingsJson.h"
#include "idv/detection/NoduleDetector.h"

#include <cstdlib>

#include "PhantomOptions.h"
#include "idv/core/Errors.h"
#include "idv/core/ItkImageIo.h"
#include "idv/dicom/MaskReader.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/phantoms/AnalyticScenes.h"
#include "idv/phantoms/BreastPhantom.h"
#include "idv/phantoms/ThoraxPhantom.h"

namespace idv::cli {

namespace fs = std::filesystem;
using importance::VolumeRef;
using nlohmann::json;

fs::path resourceDir() {
  return idv::resourceDir();
}

fs::path noduleModelFile() {
  return resourceDir() / "detection" / "nodule-model.json";
}

namespace {

struct Resolved {
  VolumeRef volume;
  std::shared_ptr<const LabelVolume> truth;  // labels that come with a phantom or analytic scene
};

template <typename T>
std::shared_ptr<const Volume<T>> share(Volume<T>&& v) {
  return std::make_shared<const Volume<T>>(std::move(v));
}

/// "size": "NXxNYxNZ" keeps the phantom's default field of view.
void applySize(const json& j, Size3& size, Vec3& spacing) {
  applySizeOption(j.value("size", std::string()), size, spacing);
}

Resolved resolveVolume(const json& j, const fs::path& dir) {
  Resolved r;
  if (j.contains("phantom")) {
    const std::string kind = j["phantom"].get<std::string>();
    const auto effects = phantoms::EffectSpec::parse(j.value("effects", "none"));
    const auto seed = j.value("seed", std::uint64_t{1});
    if (kind == "thorax") {
      phantoms::ThoraxSpec spec;
      spec.seed = seed;
      spec.effects = effects;
      applySize(j, spec.size, spec.spacing_mm);
      auto p = phantoms::makeThorax(spec);
      r.truth = std::make_shared<const LabelVolume>(std::move(p.nodules));
      r.volume = share(std::move(p.hu));
    } else if (kind == "breast-dce") {
      phantoms::BreastDceSpec spec;
      spec.seed = seed;
      spec.effects = effects;
      applySize(j, spec.size, spec.spacing_mm);
      auto p = phantoms::makeBreastDce(spec);
      const auto phase = static_cast<std::size_t>(j.value("phase", 2));
      if (phase >= p.dce.phaseCount()) {
        throw InputError("breast-dce phase " + std::to_string(phase) + " does not exist");
      }
      const Volume<std::uint16_t>& v = p.dce.phase(phase).volume;
      Volume<float> f(v.geometry());
      std::transform(v.voxels().begin(), v.voxels().end(), f.voxels().begin(),
                     [](std::uint16_t x) { return static_cast<float>(x); });
      r.truth = std::make_shared<const LabelVolume>(std::move(p.tumours));
      r.volume = share(std::move(f));
    } else {
      throw InputError("unknown phantom '" + kind + "' (thorax, breast-dce)");
    }
  } else if (j.contains("analytic")) {
    const std::string kind = j["analytic"].get<std::string>();
    const int size = j.value("size", 128);
    phantoms::AnalyticScene a = kind == "nested-spheres" ? phantoms::makeNestedSpheres(size)
                                : kind == "body-organ"
                                    ? phantoms::makeBodyOrgan(size)
                                    : throw InputError("unknown analytic scene '" + kind + "'");
    r.truth = std::make_shared<const LabelVolume>(std::move(a.labels));
    r.volume = share(std::move(a.values));
  } else if (j.contains("dicom")) {
    const fs::path p = dir / j["dicom"].get<std::string>();
    dicom::LoadedSeries s = dicom::loadPath(p, j.value("series", ""));
    const auto phase = static_cast<std::size_t>(j.value("phase", 0));
    if (phase >= s.phaseCount()) {
      throw InputError(p.string() + ": phase " + std::to_string(phase) + " does not exist");
    }
    if (s.isFloat()) {
      r.volume = share(std::move(s.float_phases[phase]));
    } else {
      r.volume = share(std::move(s.int16_phases[phase]));
    }
  } else if (j.contains("file")) {
    r.volume = share(readVolumeFile(dir / j["file"].get<std::string>()));
  } else {
    throw InputError("volume source needs one of phantom, analytic, dicom, file: " + j.dump());
  }
  return r;
}

}  // namespace

importance::Scene resolveScene(importance::SceneFile file, const fs::path& dir) {
  importance::Scene scene = std::move(file.scene);
  std::shared_ptr<const LabelVolume> truth;
  for (const json& v : file.volumes) {
    Resolved r = resolveVolume(v, dir);
    if (!truth) {
      truth = r.truth;
    }
    scene.volumes.push_back(std::move(r.volume));
  }
  const Geometry& g = scene.geometry();
  if (!file.labels.is_null()) {
    const json& l = file.labels;
    if (l.contains("truth")) {
      if (!truth) {
        throw InputError("labels 'truth' needs a phantom or analytic volume");
      }
      scene.labels = truth;
    } else if (l.contains("file")) {
      scene.labels =
          std::make_shared<const LabelVolume>(readLabelFile(dir / l["file"].get<std::string>()));
    } else if (l.contains("seg")) {
      scene.labels = std::make_shared<const LabelVolume>(
          dicom::readSegmentation(dir / l["seg"].get<std::string>(), g).labels);
    } else if (l.contains("rtstruct")) {
      scene.labels = std::make_shared<const LabelVolume>(
          dicom::readRtStruct(dir / l["rtstruct"].get<std::string>(), g).labels);
    } else {
      throw InputError("labels need one of truth, file, seg, rtstruct");
    }
  }
  if (!file.findings.is_null()) {
    if (scene.labels) {
      throw InputError("a scene takes 'labels' or 'findings', not both");
    }
    const auto* ct = std::get_if<std::shared_ptr<const CtVolume>>(&scene.volumes.front());
    std::vector<Finding> findings;
    LabelVolume regions;
    if (file.findings.contains("file")) {
      findings = readFindingsFile(dir / file.findings["file"].get<std::string>());
    } else {
      if (ct == nullptr) {
        throw InputError("findings 'detect' needs a CT volume (HU) as the scene's first volume");
      }
      detection::DetectionOptions o;
      o.model = detection::NoduleModel::readFile(noduleModelFile());
      o.probability_volume = false;
      detection::DetectionResult r = detection::detectNodules(**ct, o);
      findings = std::move(r.findings);
      regions = std::move(r.regions);
    }
    importance::FindingObjects fo = importance::importanceFromFindings(
        findings, g, file.finding_params, regions.voxels().empty() ? nullptr : &regions);
    scene.labels = fo.labels;
    for (auto& o : fo.objects) {
      scene.objects.push_back(std::move(o));
    }
  }
  scene.camera =
      importance::cameraFromJson(file.camera, g, scene.camera.width, scene.camera.height);
  return scene;
}

}  // namespace idv::cli
