#include "idv/importance/SceneJson.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "idv/core/Errors.h"

namespace idv::importance {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

Vec3 vec3(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() ||
      !j[2].is_number()) {
    throw InputError(what + " must be [x, y, z] in mm");
  }
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

double number(const json& j, const char* key, double fallback, const std::string& where) {
  if (!j.contains(key)) {
    return fallback;
  }
  if (!j[key].is_number()) {
    throw InputError(where + ": '" + key + "' must be a number");
  }
  const double v = j[key].get<double>();
  if (!std::isfinite(v)) {
    throw InputError(where + ": '" + key + "' is not finite");
  }
  return v;
}

template <typename E>
E enumFrom(const json& j, const char* key, E fallback,
           const std::vector<std::pair<const char*, E>>& names, const std::string& where) {
  if (!j.contains(key)) {
    return fallback;
  }
  const std::string v = j[key].get<std::string>();
  for (const auto& [n, e] : names) {
    if (v == n) {
      return e;
    }
  }
  std::string known;
  for (const auto& [n, e] : names) {
    known += (known.empty() ? "" : ", ") + std::string(n);
  }
  throw InputError(where + ": unknown " + key + " '" + v + "' (known: " + known + ")");
}

const std::vector<std::pair<const char*, Style>> kStyles = {{"dvr", Style::DVR},
                                                            {"contour", Style::Contour},
                                                            {"mip", Style::MIP},
                                                            {"summation", Style::Summation},
                                                            {"local-mip", Style::LocalMIP}};
const std::vector<std::pair<const char*, Compositing>> kModes = {
    {"none", Compositing::None},
    {"mimp-cylindrical", Compositing::MImPCylindrical},
    {"mimp-conical", Compositing::MImPConical},
    {"aimc-image", Compositing::AImCImage},
    {"aimc-object", Compositing::AImCObject},
    {"vpimc-local", Compositing::VPImCLocal},
    {"vpimc-global", Compositing::VPImCGlobal}};
const std::vector<std::pair<const char*, Sparseness>> kSparseness = {
    {"opacity", Sparseness::Opacity},
    {"opacity-saturation", Sparseness::OpacitySaturation},
    {"screen-door", Sparseness::ScreenDoor},
    {"style", Sparseness::Style},
    {"thinning", Sparseness::Thinning}};

ObjectSource sourceFromJson(const json& j, const std::string& where) {
  ObjectSource s;
  if (!j.is_object()) {
    throw InputError(where + ": 'source' must be an object");
  }
  if (j.contains("everything")) {
    s.kind = ObjectSource::Kind::Everything;
  } else if (j.contains("label")) {
    s.kind = ObjectSource::Kind::Label;
    if (j["label"].is_string() && j["label"].get<std::string>() == "any") {
      s.label = 0;  // every labelled voxel
    } else {
      const int l = j["label"].get<int>();
      if (l < 1 || l > 65535) {
        throw InputError(where + ": label must be 1..65535 or \"any\"");
      }
      s.label = static_cast<std::uint16_t>(l);
    }
  } else if (j.contains("range")) {
    s.kind = ObjectSource::Kind::IntensityRange;
    s.lo = j["range"].at(0).get<double>();
    s.hi = j["range"].at(1).get<double>();
  } else if (j.contains("sphere")) {
    s.kind = ObjectSource::Kind::Sphere;
    s.a = vec3(j["sphere"].at("center"), where + ": sphere center");
    s.radius_mm = number(j["sphere"], "radius", 0.0, where);
  } else if (j.contains("cylinder")) {
    s.kind = ObjectSource::Kind::Cylinder;
    s.a = vec3(j["cylinder"].at("from"), where + ": cylinder from");
    s.b = vec3(j["cylinder"].at("to"), where + ": cylinder to");
    s.radius_mm = number(j["cylinder"], "radius", 0.0, where);
  } else if (j.contains("box")) {
    s.kind = ObjectSource::Kind::Box;
    s.a = vec3(j["box"].at("min"), where + ": box min");
    s.b = vec3(j["box"].at("max"), where + ": box max");
  } else {
    throw InputError(where +
                     ": source needs one of everything, label, range, sphere, cylinder, box");
  }
  if ((s.kind == ObjectSource::Kind::Sphere || s.kind == ObjectSource::Kind::Cylinder) &&
      !(s.radius_mm > 0.0)) {
    throw InputError(where + ": radius must be positive");
  }
  return s;
}

}  // namespace

std::string toString(Style s) {
  for (const auto& [n, e] : kStyles) {
    if (e == s) {
      return n;
    }
  }
  return "dvr";
}
std::string toString(Compositing c) {
  for (const auto& [n, e] : kModes) {
    if (e == c) {
      return n;
    }
  }
  return "none";
}

TransferFunction transferFunctionFromJson(const json& j, const fs::path& resources,
                                          const std::string& where) {
  if (j.contains("preset")) {
    const std::string name = j["preset"].get<std::string>();
    if (name.find('/') != std::string::npos || name.find("..") != std::string::npos) {
      throw InputError(where + ": transfer-function preset '" + name + "' is not a plain name");
    }
    const fs::path file = resources / "tf" / (name + ".json");
    std::ifstream in(file);
    if (!in) {
      throw InputError(where + ": unknown transfer-function preset '" + name + "' (no " +
                       file.string() + ")");
    }
    json preset;
    try {
      in >> preset;
    } catch (const json::exception& e) {
      throw InputError(file.string() + ": " + e.what());
    }
    return transferFunctionFromJson(preset, resources, file.string());
  }
  if (!j.contains("points") || !j["points"].is_array() || j["points"].empty()) {
    throw InputError(
        where + ": transfer function needs 'preset' or 'points' [[value, r, g, b, opacity], ...]");
  }
  std::vector<TfPoint> points;
  for (const json& p : j["points"]) {
    if (!p.is_array() || p.size() != 5) {
      throw InputError(where + ": each transfer-function point is [value, r, g, b, opacity]");
    }
    const TfPoint point{p[0].get<double>(), p[1].get<double>(), p[2].get<double>(),
                        p[3].get<double>(), p[4].get<double>()};
    for (const double c : {point.r, point.g, point.b, point.opacity}) {
      if (!(c >= 0.0 && c <= 1.0)) {  // also false for NaN
        throw InputError(where + ": transfer-function point " + std::to_string(points.size() + 1) +
                         ": colour and opacity must lie in [0, 1]");
      }
    }
    if (!std::isfinite(point.value)) {
      throw InputError(where + ": transfer-function point " + std::to_string(points.size() + 1) +
                       ": the value must be finite");
    }
    points.push_back(point);
  }
  try {
    return TransferFunction(points, number(j, "reference_mm", 1.0, where));
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

SceneFile parseScene(const std::string& text, const std::string& where, const fs::path& resources) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(where + ": not valid JSON: " + e.what());
  }
  SceneFile out;
  try {
    if (!j.contains("volumes") || !j["volumes"].is_array() || j["volumes"].empty()) {
      throw InputError(where + ": 'volumes' must list at least one volume source");
    }
    for (const json& v : j["volumes"]) {
      out.volumes.push_back(v);
    }
    out.labels = j.value("labels", json());
    if (j.contains("findings")) {
      const json& f = j["findings"];
      const std::string w = where + ": findings";
      if (!f.is_object() || (!f.value("detect", false) && !f.contains("file"))) {
        throw InputError(w + " needs \"detect\": true or a \"file\"");
      }
      out.findings = f;
      FindingImportanceParams& p = out.finding_params;
      if (f.contains("focus_importance")) {
        const auto v = f["focus_importance"].get<std::vector<double>>();
        if (v.size() != 2) {
          throw InputError(w + ": focus_importance needs [min, max]");
        }
        p.focus_min = v[0];
        p.focus_max = v[1];
      }
      p.min_probability = number(f, "min_probability", p.min_probability, w);
      if (f.contains("context_bands_mm")) {
        p.band_mm = f["context_bands_mm"].get<std::vector<double>>();
      }
      if (f.contains("context_importance")) {
        p.band_importance = f["context_importance"].get<std::vector<double>>();
      }
      p.shaded = f.value("shaded", false);
      p.focus_tf = transferFunctionFromJson(f.value("focus_tf", json{{"preset", "nodule-red"}}),
                                            resources, w);
      p.context_tf = transferFunctionFromJson(f.value("context_tf", json{{"preset", "ct-lung"}}),
                                              resources, w);
      if (p.band_importance.size() != p.band_mm.size() + 1) {
        throw InputError(w + ": context_importance needs one value per band and one for the rest");
      }
      if (!(p.min_probability >= 0.0 && p.min_probability <= 1.0)) {
        throw InputError(w + ": min_probability must lie in [0, 1]");
      }
      for (const double v : p.band_importance) {
        if (!(v >= 0.0) || !std::isfinite(v)) {
          throw InputError(w + ": context importances must be finite and >= 0");
        }
      }
      if (!(p.focus_min >= 0.0) || !(p.focus_max >= p.focus_min) || !std::isfinite(p.focus_max)) {
        throw InputError(w + ": focus_importance needs 0 <= min <= max");
      }
    }
    const bool hasObjects =
        j.contains("objects") && j["objects"].is_array() && !j["objects"].empty();
    if (!hasObjects && out.findings.is_null()) {
      throw InputError(where + ": 'objects' must list at least one object");
    }
    Scene& s = out.scene;
    for (const json& o : j.value("objects", json::array())) {
      SceneObject obj;
      obj.name = o.value("name", "object " + std::to_string(s.objects.size() + 1));
      obj.annotation = o.value("annotation", std::string());
      const std::string w = where + ": object '" + obj.name + "'";
      if (!o.contains("source")) {
        throw InputError(w + " has no 'source'");
      }
      obj.source = sourceFromJson(o["source"], w);
      if (o.contains("importance") && !o["importance"].is_number()) {
        throw InputError(w + ": importance must be a number");
      }
      obj.importance = number(o, "importance", 1.0, w);
      if (obj.importance < 0.0) {
        throw InputError(w + ": importance " + std::to_string(obj.importance) + " is negative");
      }
      obj.focus = o.value("focus", false);
      obj.volume = o.value("volume", 0);
      if (!o.contains("tf")) {
        throw InputError(w + " has no transfer function 'tf'");
      }
      obj.tf = transferFunctionFromJson(o["tf"], resources, w);
      obj.style = enumFrom(o, "style", Style::DVR, kStyles, w);
      obj.sparse_style = enumFrom(o, "sparse_style", Style::Contour, kStyles, w);
      obj.sparseness = enumFrom(o, "sparseness", Sparseness::Opacity, kSparseness, w);
      obj.shaded = o.value("shaded", false);
      obj.opacity_scale = number(o, "opacity_scale", 1.0, w);
      if (!(obj.opacity_scale >= 0.0) || !std::isfinite(obj.opacity_scale)) {
        throw InputError(w + ": opacity_scale must be finite and >= 0");
      }
      if (o.contains("contour")) {
        obj.contour_kgc = number(o["contour"], "kgc", obj.contour_kgc, w);
        obj.contour_kgs = number(o["contour"], "kgs", obj.contour_kgs, w);
        obj.contour_kge = number(o["contour"], "kge", obj.contour_kge, w);
      }
      obj.local_mip_threshold = number(o, "local_mip_threshold", 0.0, w);
      if (o.contains("summation")) {
        const json& m = o["summation"];
        obj.summation_lo = number(m, "lo", obj.summation_lo, w);
        obj.summation_hi = number(m, "hi", obj.summation_hi, w);
        obj.summation_length_mm = number(m, "length_mm", obj.summation_length_mm, w);
        const std::string map = m.value("map", std::string("grey"));
        if (map != "grey" && map != "tf") {
          throw InputError(w + ": summation map '" + map + "' is neither 'grey' nor 'tf'");
        }
        obj.summation_grey = map == "grey";
      }
      s.objects.push_back(std::move(obj));
    }
    s.compositing = enumFrom(j, "compositing", Compositing::None, kModes, where);
    if (j.contains("effects")) {
      const json& e = j["effects"];
      s.effects.cutout_slope = number(e, "cutout_slope", s.effects.cutout_slope, where);
      s.effects.fast_cutout = e.value("fast_cutout", false);
      s.effects.exact_tier_footprints = e.value("exact_tier_footprints", false);
      s.effects.max_cut_tiers = e.value("max_cut_tiers", s.effects.max_cut_tiers);
      if (s.effects.max_cut_tiers < 1 || s.effects.max_cut_tiers > 4) {
        throw InputError(where + ": max_cut_tiers must be 1..4");
      }
      s.effects.footprint_dilation_px =
          number(e, "footprint_dilation_px", s.effects.footprint_dilation_px, where);
      s.effects.halo = e.value("halo", false);
      s.effects.halo_width_px = number(e, "halo_width_px", s.effects.halo_width_px, where);
      if (e.contains("halo_rgb")) {
        s.effects.halo_rgb = e["halo_rgb"].get<std::array<double, 3>>();
      }
      s.effects.wall_layer_mm = number(e, "wall_layer_mm", s.effects.wall_layer_mm, where);
      s.effects.tone_shading = e.value("tone_shading", false);
      s.effects.labels = e.value("labels", false);
      s.effects.light_azimuth_deg =
          number(e, "light_azimuth_deg", s.effects.light_azimuth_deg, where);
      s.effects.light_elevation_deg =
          number(e, "light_elevation_deg", s.effects.light_elevation_deg, where);
      s.effects.fast_gradients = e.value("fast_gradients", false);
      s.effects.visibility = e.value("visibility", false);
      s.effects.vpimc_epsilon = number(e, "vpimc_epsilon", s.effects.vpimc_epsilon, where);
      s.effects.vpimc_max_iterations =
          e.value("vpimc_max_iterations", s.effects.vpimc_max_iterations);
      s.effects.vpimc_normalised = e.value("vpimc_normalised", false);
      s.effects.vpimc_downsample = e.value("vpimc_downsample", s.effects.vpimc_downsample);
      if (!(s.effects.vpimc_epsilon > 0.0) || s.effects.vpimc_max_iterations < 1 ||
          s.effects.vpimc_downsample < 1) {
        throw InputError(
            where + ": vpimc_epsilon must be > 0, vpimc_max_iterations and vpimc_downsample >= 1");
      }
    }
    s.sample_distance_mm = number(j, "sample_distance_mm", 0.5, where);
    if (j.contains("background")) {
      s.background = j["background"].get<std::array<double, 3>>();
    }
    const json image = j.value("image", json::object());
    s.camera.width = image.value("width", 512);
    s.camera.height = image.value("height", 512);
    out.camera = j.value("camera", json::object());
  } catch (const json::exception& e) {
    throw InputError(where + ": " + e.what());
  }
  return out;
}

SceneFile readSceneFile(const fs::path& file, const fs::path& resources) {
  std::ifstream in(file);
  if (!in) {
    throw InputError(file.string() + ": cannot open scene file");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScene(ss.str(), file.string(), resources);
}

Camera cameraFromJson(const json& j, const Geometry& grid, int width, int height) {
  try {
    if (j.contains("position")) {
      Camera c;
      c.position = vec3(j["position"], "camera position");
      c.focal_point = vec3(j.at("focal_point"), "camera focal_point");
      c.view_up = j.contains("view_up") ? vec3(j["view_up"], "camera view_up") : Vec3{0, 0, 1};
      c.view_angle_deg = j.value("view_angle", 30.0);
      c.parallel = j.value("parallel", false);
      c.parallel_scale_mm = j.value("parallel_scale", 100.0);
      c.width = width;
      c.height = height;
      c.validate();
      return c;
    }
    Vec3 from{0, -1, 0};  // anterior: the patient seen from the front
    if (j.contains("from")) {
      if (j["from"].is_string()) {
        const std::string f = j["from"].get<std::string>();
        if (f == "anterior") {
          from = {0, -1, 0};
        } else if (f == "posterior") {
          from = {0, 1, 0};
        } else if (f == "left") {
          from = {1, 0, 0};
        } else if (f == "right") {
          from = {-1, 0, 0};
        } else if (f == "superior") {
          from = {0, 0, 1};
        } else if (f == "inferior") {
          from = {0, 0, -1};
        } else {
          throw InputError(
              "camera 'from' must be anterior, posterior, left, right, superior, inferior or [x, "
              "y, z]");
        }
      } else {
        from = normalized(vec3(j["from"], "camera from"));
      }
    }
    Vec3 up = std::abs(from[2]) > 0.9 ? Vec3{0, -1, 0} : Vec3{0, 0, 1};
    // Azimuth about the up axis, then elevation towards it (degrees).
    const double az = j.value("azimuth", 0.0) * std::numbers::pi / 180.0;
    const double el = j.value("elevation", 0.0) * std::numbers::pi / 180.0;
    auto rotate = [](const Vec3& v, const Vec3& k, double a) {
      return std::cos(a) * v + std::sin(a) * cross(k, v) + (dot(k, v) * (1 - std::cos(a))) * k;
    };
    from = rotate(from, up, az);
    const Vec3 side = normalized(cross(up, from));
    from = rotate(from, side, -el);
    up = rotate(up, side, -el);
    Camera c = Camera::framing(grid, from, up, width, height, j.value("parallel", false));
    if (j.contains("zoom")) {
      const double z = j["zoom"].get<double>();
      if (!(z > 0.0)) {
        throw InputError("camera zoom must be positive");
      }
      c.parallel_scale_mm /= z;
      c.position = c.focal_point + (1.0 / z) * (c.position - c.focal_point);
    }
    c.validate();
    return c;
  } catch (const json::exception& e) {
    throw InputError(std::string("camera: ") + e.what());
  }
}

}  // namespace idv::importance
