#include "idv/detection/NoduleModel.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "idv/core/Errors.h"

namespace idv::detection {

namespace {

const std::vector<std::string>& baseFeatureNames() {
  static const std::vector<std::string> names{
      "log_response", "ratio31",    "sphericity",         "log_volume", "contrast",
      "leak",         "vesselness", "log_diameter_ratio", "exits",      "inscribed_ratio"};
  return names;
}

}  // namespace

// The sub-solid path's candidates come from another image (the windowed lungs), so the same
// feature means something else there: each base feature also enters times the path flag (its
// own weight for that path), and the flag itself (its own bias).
std::vector<std::string> modelFeatureNames() {
  std::vector<std::string> names = baseFeatureNames();
  for (const std::string& n : baseFeatureNames()) {
    names.push_back("subsolid_" + n);
  }
  names.emplace_back("subsolid_path");
  return names;
}

std::vector<double> modelFeatures(const CandidateFeatures& f) {
  const double l1 = std::abs(f.blob.eigen.l1);
  const double ratio31 = l1 > 0.0 ? std::abs(f.blob.eigen.l3) / l1 : 0.0;
  const double dr = f.scale_diameter_mm > 0.0 && f.diameter_mm > 0.0
                        ? std::log(f.diameter_mm / f.scale_diameter_mm)
                        : -3.0;
  std::vector<double> x{
      std::log1p(std::max(0.0, f.blob.response)),
      ratio31,
      f.sphericity,
      std::log1p(f.volume_mm3),
      (f.core_hu - f.background_hu) / 1000.0,
      f.leak_fraction,
      f.vesselness,
      dr,
      static_cast<double>(std::min(f.exits, 6)),
      f.diameter_mm > 0.0 ? std::min(2.0, 2.0 * f.inscribed_radius_mm / f.diameter_mm) : 0.0};
  const double path = f.blob.subsolid ? 1.0 : 0.0;
  const std::size_t base = x.size();
  for (std::size_t i = 0; i < base; ++i) {
    x.push_back(path * x[i]);
  }
  x.push_back(path);
  return x;
}

double NoduleModel::probability(const std::vector<double>& x) const {
  if (x.size() != weights.size()) {
    throw InputError("nodule model expects " + std::to_string(weights.size()) + " features, got " +
                     std::to_string(x.size()));
  }
  double z = bias;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double v = std::isfinite(x[i]) ? x[i] : mean[i];
    z += weights[i] * (v - mean[i]) / scale[i];
  }
  z = std::clamp(z, -40.0, 40.0);
  return 1.0 / (1.0 + std::exp(-z));
}

nlohmann::json NoduleModel::toJson() const {
  return {{"kind", "idv-nodule-model"},
          {"version", 1},
          {"features", names},
          {"mean", mean},
          {"scale", scale},
          {"weights", weights},
          {"bias", bias},
          {"provenance", provenance}};
}

NoduleModel NoduleModel::fromJson(const nlohmann::json& j) {
  if (!j.is_object() || j.value("kind", "") != "idv-nodule-model") {
    throw InputError("not an idv nodule model (\"kind\" must be \"idv-nodule-model\")");
  }
  NoduleModel m;
  try {
    m.names = j.at("features").get<std::vector<std::string>>();
    m.mean = j.at("mean").get<std::vector<double>>();
    m.scale = j.at("scale").get<std::vector<double>>();
    m.weights = j.at("weights").get<std::vector<double>>();
    m.bias = j.at("bias").get<double>();
    m.provenance = j.value("provenance", "");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("nodule model: ") + e.what());
  }
  if (m.names != modelFeatureNames()) {
    throw InputError(
        "nodule model was fitted for other features; refit it with idv-fit-nodule-model");
  }
  const std::size_t n = m.names.size();
  if (m.mean.size() != n || m.scale.size() != n || m.weights.size() != n) {
    throw InputError("nodule model: mean, scale and weights must have one value per feature");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(m.mean[i]) || !std::isfinite(m.weights[i]) || !(m.scale[i] > 0.0)) {
      throw InputError("nodule model: feature " + m.names[i] +
                       " has a non-finite weight or a scale <= 0");
    }
  }
  if (!std::isfinite(m.bias)) {
    throw InputError("nodule model: bias is not finite");
  }
  return m;
}

NoduleModel NoduleModel::readFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw InputError(file.string() + ": cannot open the nodule model");
  }
  try {
    return fromJson(nlohmann::json::parse(in));
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file.string() + ": " + e.what());
  } catch (const InputError& e) {
    throw InputError(file.string() + ": " + e.what());
  }
}

NoduleModel NoduleModel::fit(const std::vector<std::vector<double>>& x, const std::vector<int>& y,
                             double l2, FitReport* report) {
  if (x.empty() || x.size() != y.size()) {
    throw InputError("model fit needs one label per sample and at least one sample");
  }
  const std::size_t n = x.size();
  const std::size_t d = x.front().size();
  NoduleModel m;
  m.names = modelFeatureNames();
  m.mean.assign(d, 0.0);
  m.scale.assign(d, 0.0);
  for (const auto& row : x) {
    for (std::size_t i = 0; i < d; ++i) {
      m.mean[i] += row[i] / static_cast<double>(n);
    }
  }
  for (const auto& row : x) {
    for (std::size_t i = 0; i < d; ++i) {
      m.scale[i] += (row[i] - m.mean[i]) * (row[i] - m.mean[i]) / static_cast<double>(n);
    }
  }
  for (double& s : m.scale) {
    s = s > 1e-18 ? std::sqrt(s) : 1.0;  // a constant feature keeps weight 0 under l2
  }
  // Newton on [bias, w] with the standardised design; the bias is not regularised.
  std::vector<std::vector<double>> z(n, std::vector<double>(d + 1, 1.0));
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t i = 0; i < d; ++i) {
      z[r][i + 1] = (x[r][i] - m.mean[i]) / m.scale[i];
    }
  }
  std::vector<double> beta(d + 1, 0.0);
  FitReport rep;
  for (rep.iterations = 1; rep.iterations <= 100; ++rep.iterations) {
    std::vector<double> grad(d + 1, 0.0);
    std::vector<std::vector<double>> hess(d + 1, std::vector<double>(d + 1, 0.0));
    for (std::size_t r = 0; r < n; ++r) {
      double t = 0.0;
      for (std::size_t i = 0; i <= d; ++i) {
        t += beta[i] * z[r][i];
      }
      const double p = 1.0 / (1.0 + std::exp(-std::clamp(t, -40.0, 40.0)));
      const double w = std::max(p * (1.0 - p), 1e-12);
      for (std::size_t i = 0; i <= d; ++i) {
        grad[i] += (p - static_cast<double>(y[r])) * z[r][i];
        for (std::size_t k = 0; k <= d; ++k) {
          hess[i][k] += w * z[r][i] * z[r][k];
        }
      }
    }
    for (std::size_t i = 1; i <= d; ++i) {
      grad[i] += l2 * beta[i];
      hess[i][i] += l2;
    }
    // Solve hess * step = grad (Gaussian elimination with partial pivoting; d is small).
    std::vector<std::vector<double>> a = hess;
    std::vector<double> b = grad;
    const std::size_t k = d + 1;
    for (std::size_t c = 0; c < k; ++c) {
      std::size_t piv = c;
      for (std::size_t r = c + 1; r < k; ++r) {
        if (std::abs(a[r][c]) > std::abs(a[piv][c])) {
          piv = r;
        }
      }
      std::swap(a[c], a[piv]);
      std::swap(b[c], b[piv]);
      if (std::abs(a[c][c]) < 1e-300) {
        continue;
      }
      for (std::size_t r = c + 1; r < k; ++r) {
        const double q = a[r][c] / a[c][c];
        for (std::size_t cc = c; cc < k; ++cc) {
          a[r][cc] -= q * a[c][cc];
        }
        b[r] -= q * b[c];
      }
    }
    std::vector<double> step(k, 0.0);
    for (std::size_t c = k; c-- > 0;) {
      double s = b[c];
      for (std::size_t cc = c + 1; cc < k; ++cc) {
        s -= a[c][cc] * step[cc];
      }
      step[c] = std::abs(a[c][c]) < 1e-300 ? 0.0 : s / a[c][c];
    }
    double change = 0.0;
    for (std::size_t i = 0; i < k; ++i) {
      beta[i] -= step[i];
      change = std::max(change, std::abs(step[i]));
    }
    if (change < 1e-8) {
      rep.converged = true;
      break;
    }
  }
  rep.iterations = std::min(rep.iterations, 100);
  double loss = 0.0;
  for (std::size_t r = 0; r < n; ++r) {
    double t = 0.0;
    for (std::size_t i = 0; i <= d; ++i) {
      t += beta[i] * z[r][i];
    }
    const double p =
        std::clamp(1.0 / (1.0 + std::exp(-std::clamp(t, -40.0, 40.0))), 1e-12, 1.0 - 1e-12);
    loss -= y[r] != 0 ? std::log(p) : std::log(1.0 - p);
  }
  rep.log_loss = loss / static_cast<double>(n);
  m.bias = beta[0];
  m.weights.assign(beta.begin() + 1, beta.end());
  if (report != nullptr) {
    *report = rep;
  }
  return m;
}

}  // namespace idv::detection
