// Small helpers the benchmark programs share: the median of repeated timings (0 for none) and
// the common `--quick` / `--out FILE` arguments.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

namespace idv::bench {

inline double median(std::vector<double> v) {
  if (v.empty()) {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct QuickOut {
  bool quick = false;
  std::string out;
};

/// Reads `--quick` and `--out FILE` (default `default_out`); other arguments are ignored.
inline QuickOut parseQuickOut(int argc, char** argv, std::string default_out) {
  QuickOut a{false, std::move(default_out)};
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--quick") {
      a.quick = true;
    } else if (s == "--out" && i + 1 < argc) {
      a.out = argv[++i];
    }
  }
  return a;
}

}  // namespace idv::bench
