// The calibrated candidate model: logistic regression on standardised candidate features,
// p = 1 / (1 + exp(-(b + sum_i w_i (x_i - mean_i) / scale_i))). Its parameters are fitted by
// `idv-fit-nodule-model` (apps/fit-nodule-model) on thorax phantoms of training seeds and stored in
// resources/detection/nodule-model.json; fit() is the L2-regularised Newton (IRLS) solver it
// uses.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "idv/detection/CandidateFeatures.h"

namespace idv::detection {

/// The feature vector the model reads, and its names (the JSON records them).
std::vector<double> modelFeatures(const CandidateFeatures& f);
std::vector<std::string> modelFeatureNames();

struct FitReport {
  int iterations = 0;
  bool converged = false;
  double log_loss = 0.0;  ///< mean over the samples
};

class NoduleModel {
 public:
  [[nodiscard]] double probability(const std::vector<double>& features) const;
  [[nodiscard]] double probability(const CandidateFeatures& f) const {
    return probability(modelFeatures(f));
  }

  [[nodiscard]] nlohmann::json toJson() const;
  /// Throws InputError naming the problem when the JSON is not a model for these features.
  static NoduleModel fromJson(const nlohmann::json& j);
  /// Throws InputError naming the file.
  static NoduleModel readFile(const std::filesystem::path& file);

  /// Fits on rows x (modelFeatures) with labels y (0/1); l2 on the standardised weights.
  static NoduleModel fit(const std::vector<std::vector<double>>& x, const std::vector<int>& y,
                         double l2, FitReport* report = nullptr);

  std::vector<std::string> names;
  std::vector<double> mean;
  std::vector<double> scale;
  std::vector<double> weights;
  double bias = 0.0;
  std::string provenance;  ///< how it was fitted (seeds, phantom effects), for the record
};

}  // namespace idv::detection
