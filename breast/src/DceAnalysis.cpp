#include "idv/breast/DceAnalysis.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "idv/core/Errors.h"

namespace idv::breast {
namespace {

nlohmann::json vec(const Vec3& v) {
  return nlohmann::json::array({v[0], v[1], v[2]});
}

nlohmann::json optional(const std::optional<double>& d) {
  return d ? nlohmann::json(*d) : nlohmann::json(nullptr);
}

std::string sideName(BodySide s) {
  return s == BodySide::Left ? "left" : s == BodySide::Right ? "right" : "unknown";
}

}  // namespace

LesionCurve curveOver(const DceSeries& dce, const std::vector<std::int64_t>& voxels,
                      const KineticRules& rules) {
  LesionCurve c;
  c.signal.assign(dce.phases.size(), 0.0);
  c.relative.assign(dce.phases.size(), 0.0);
  if (voxels.empty()) {
    return c;
  }
  for (std::size_t p = 0; p < dce.phases.size(); ++p) {
    double sum = 0.0;
    for (const std::int64_t v : voxels) {
      sum += dce.phases[p]->data()[v];
    }
    c.signal[p] = sum / static_cast<double>(voxels.size());
  }
  const double s0 = c.signal.front();
  if (s0 > 0.0) {
    for (std::size_t p = 0; p < c.signal.size(); ++p) {
      c.relative[p] = (c.signal[p] - s0) / s0;
    }
  }
  c.kinetics = assessKinetics(dce.times_s, c.signal, rules);
  return c;
}

DceAnalysis analyseDce(const DceSeries& dce, const LabelVolume* mask, const DceOptions& o,
                       ProgressDelegate* progress) {
  dce.validate();
  if (mask != nullptr && !mask->geometry().sameGrid(dce.geometry())) {
    throw InputError("DCE analysis: the tumour mask is not on the study's grid");
  }
  ProgressScope scope(progress, "Analysing the DCE study");
  DceAnalysis a;
  const Size3 size = dce.geometry().size();
  const bool registrable = std::min({size.x, size.y, size.z}) >= kMotionMinVoxels;
  if (o.motion_correction && !registrable) {
    a.warnings.push_back("motion correction skipped: the study has fewer than " +
                         std::to_string(kMotionMinVoxels) +
                         " voxels along an axis; phases analysed as acquired");
  }
  if (o.motion_correction && registrable && dce.phases.size() > 1) {
    ProgressRange share(progress, 0.0, 0.6);
    MotionCorrected m = correctMotion(dce, o.motion, &share);
    a.dce = std::move(m.dce);
    a.motion = std::move(m.alignments);
  } else {
    a.dce = dce;
  }
  scope.update(0.6);
  a.anatomy = findBreastAnatomy(*a.dce.phases.front());
  scope.update(0.7);
  if (mask == nullptr) {
    a.lesion_labels = LabelVolume(dce.geometry());
    a.warnings.push_back("no tumour mask: no lesions are measured");
    return a;
  }
  LesionSet set = splitLesions(*mask, o.min_lesion_mm3);
  a.lesion_labels = std::move(set.labels);
  a.warnings.insert(a.warnings.end(), set.warnings.begin(), set.warnings.end());
  if (set.lesions.empty()) {
    a.warnings.push_back("the tumour mask holds no lesion of at least " +
                         std::to_string(o.min_lesion_mm3) + " mm^3");
  }
  for (Lesion& l : set.lesions) {
    LesionReport r;
    r.measures = measureLesion(a.anatomy, l.voxels);
    r.curve = curveOver(a.dce, l.voxels, o.rules);
    l.voxels.clear();  // kept once, in lesion_labels
    r.lesion = std::move(l);
    a.lesions.push_back(std::move(r));
    scope.update(0.7 + 0.3 * static_cast<double>(a.lesions.size()) /
                           static_cast<double>(set.lesions.size()));
  }
  return a;
}

BodySide markNipple(DceAnalysis& a, const Vec3& point) {
  const BodySide side = markNipple(a.anatomy, point);
  // Each lesion's voxels, gathered in one pass by its label (lesion_labels holds the ids).
  std::uint16_t top = 0;
  for (const LesionReport& r : a.lesions) {
    top = std::max(top, r.lesion.id);
  }
  std::vector<std::vector<std::int64_t>> voxels(std::size_t{top} + 1);
  const std::uint16_t* l = a.lesion_labels.voxels().data();
  for (std::size_t v = 0; v < a.lesion_labels.voxels().voxelCount(); ++v) {
    if (l[v] != 0 && l[v] <= top) {
      voxels[l[v]].push_back(static_cast<std::int64_t>(v));
    }
  }
  for (LesionReport& r : a.lesions) {
    r.measures = measureLesion(a.anatomy, voxels[r.lesion.id]);
  }
  return side;
}

nlohmann::json lesionsJson(const DceAnalysis& a) {
  nlohmann::json lesions = nlohmann::json::array();
  for (const LesionReport& r : a.lesions) {
    const LesionMeasures& m = r.measures;
    nlohmann::json kinetics = nullptr;
    if (r.curve.kinetics) {
      const KineticAssessment& k = *r.curve.kinetics;
      kinetics = {{"type", std::string(toString(k.type))},
                  {"initial", std::string(toString(k.initial))},
                  {"initial_enhancement", k.initial_enhancement},
                  {"delayed_change", k.delayed_change},
                  {"peak_phase", k.peak_phase}};
    }
    lesions.push_back(
        {{"id", r.lesion.id},
         {"name", r.lesion.name},
         {"mask_label", r.lesion.mask_label},
         {"side", sideName(m.side)},
         {"center_lps", vec(m.center_lps)},
         {"volume_mm3", m.volume_mm3},
         {"extent_mm", {{"lr", m.extent_mm[0]}, {"ap", m.extent_mm[1]}, {"cc", m.extent_mm[2]}}},
         {"largest_diameter_mm", m.largest_diameter_mm},
         {"largest_diameter_lps", {vec(m.diameter_from_lps), vec(m.diameter_to_lps)}},
         {"kinetics", kinetics},
         {"curve",
          {{"times_s", a.dce.times_s},
           {"signal", r.curve.signal},
           {"relative_enhancement", r.curve.relative}}},
         {"distance_to_skin_mm", optional(m.distance_to_skin_mm)},
         {"distance_to_chest_wall_mm", optional(m.distance_to_chest_wall_mm)},
         {"distance_to_nipple_mm", optional(m.distance_to_nipple_mm)},
         {"notes", m.notes}});
  }
  nlohmann::json motion = nlohmann::json::array();
  for (const PhaseAlignment& al : a.motion) {
    motion.push_back({{"phase", al.phase},
                      {"translation_mm", vec(al.translation_mm)},
                      {"rotation_deg", vec(al.rotation_deg)},
                      {"max_displacement_mm", al.max_displacement_mm},
                      {"mutual_information_before", al.metric_before},
                      {"mutual_information_after", al.metric_after},
                      {"iterations", al.iterations}});
  }
  nlohmann::json nipples = nlohmann::json::object();
  nlohmann::json sources = nlohmann::json::object();
  const auto source = [](bool marked) {
    return marked ? "marked by the reader" : "most anterior skin point";
  };
  if (a.anatomy.nipple_right) {
    nipples["right"] = vec(*a.anatomy.nipple_right);
    sources["right"] = source(a.anatomy.nipple_right_marked);
  }
  if (a.anatomy.nipple_left) {
    nipples["left"] = vec(*a.anatomy.nipple_left);
    sources["left"] = source(a.anatomy.nipple_left_marked);
  }
  return {{"lesions", lesions},
          {"motion_correction", {{"applied", !a.motion.empty()}, {"phases", motion}}},
          {"nipples_lps", nipples},
          {"nipples_source", sources},
          {"warnings", a.warnings}};
}

}  // namespace idv::breast
