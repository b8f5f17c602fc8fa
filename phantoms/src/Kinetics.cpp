#include "idv/phantoms/Kinetics.h"

#include <algorithm>
#include <cmath>

namespace idv::phantoms {

std::string_view toString(KineticType k) {
  switch (k) {
    case KineticType::Persistent:
      return "persistent";
    case KineticType::Plateau:
      return "plateau";
    case KineticType::Washout:
      return "washout";
  }
  return "plateau";
}

std::optional<KineticType> kineticFromString(std::string_view s) {
  if (s == "persistent") {
    return KineticType::Persistent;
  }
  if (s == "plateau") {
    return KineticType::Plateau;
  }
  if (s == "washout") {
    return KineticType::Washout;
  }
  return std::nullopt;
}

double KineticCurve::relative(double t) const {
  if (t <= arrival_s) {
    return 0.0;
  }
  const double dt = t - arrival_s;
  return enhancement * (1.0 - std::exp(-dt / uptake_tau_s)) * (1.0 + late_slope * dt / 300.0);
}

KineticCurve KineticCurve::typical(KineticType k, double enhancement) {
  KineticCurve c;
  c.enhancement = enhancement;
  switch (k) {
    case KineticType::Persistent:
      c.uptake_tau_s = 90.0;
      c.late_slope = 0.35;
      break;
    case KineticType::Plateau:
      c.uptake_tau_s = 40.0;
      c.late_slope = 0.0;
      break;
    case KineticType::Washout:
      c.uptake_tau_s = 30.0;
      c.late_slope = -0.35;
      break;
  }
  return c;
}

}  // namespace idv::phantoms
