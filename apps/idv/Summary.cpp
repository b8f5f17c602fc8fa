#include "Summary.h"

#include <cstdio>
#include <ostream>
#include <string>

namespace idv::cli {

namespace {

std::string oneDecimal(double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f", a);
  return buf;
}

void printLesions(std::ostream& os, const phantoms::PhantomTruth& truth) {
  os << "  id   type          shape      context         side   diam(mm)  vol(mm3)   centre LPS "
        "(mm)\n";
  for (const auto& l : truth.lesions) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "  %-4s %-13s %-10s %-15s %-6s %8.1f %9.1f   (%.1f, %.1f, %.1f)", l.name.c_str(),
                  std::string(toString(l.type)).c_str(), l.shape.c_str(),
                  (l.kinetics.empty() ? l.context : l.kinetics).c_str(),
                  std::string(toString(l.side)).c_str(), l.diameter_mm, l.volume_mm3,
                  l.center_lps[0], l.center_lps[1], l.center_lps[2]);
    os << line << "\n";
  }
}

void printEffects(std::ostream& os, const phantoms::EffectSpec& e) {
  const auto names = e.enabled();
  os << "  effects: ";
  if (names.empty()) {
    os << "none (piecewise-constant values)";
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    os << (i ? ", " : "") << names[i];
  }
  os << "\n";
}

}  // namespace

void printThoraxSummary(std::ostream& os, const phantoms::ThoraxPhantom& p,
                        const phantoms::WrittenPhantom& w, double seconds) {
  os << "thorax CT phantom (seed " << p.truth.seed << ") in " << oneDecimal(seconds) << " s\n";
  os << "  grid: " << p.hu.geometry().describe() << "\n";
  printEffects(os, p.truth.effects);
  os << "  series: " << w.dir.string() << "/CT (" << p.hu.size().z
     << " CT images), SEG: " << w.seg.string() << ", truth: " << w.truth.string() << "\n";
  os << "  " << p.truth.lesions.size() << " nodules:\n";
  printLesions(os, p.truth);
}

void printBreastSummary(std::ostream& os, const phantoms::BreastPhantom& p,
                        const phantoms::WrittenPhantom& w, double seconds) {
  os << "breast DCE-MRI phantom (seed " << p.truth.seed << ") in " << oneDecimal(seconds) << " s\n";
  os << "  grid: " << p.dce.geometry().describe() << "\n";
  printEffects(os, p.truth.effects);
  os << "  " << p.dce.phaseCount() << " phases at";
  for (double t : p.dce.times()) {
    os << " " << t;
  }
  os << " s: " << w.dir.string() << "/MR/phase-N, SEG: " << w.seg.string()
     << ", truth: " << w.truth.string() << "\n";
  os << "  " << p.truth.lesions.size() << " tumours:\n";
  printLesions(os, p.truth);
}

}  // namespace idv::cli
