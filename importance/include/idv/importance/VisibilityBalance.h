// Global visibility-preserving importance compositing (thesis Sec. 5.2, Eq. 5.2): each object's
// opacity transfer function is scaled until its share of the total visibility equals its share
// of the importance, V_o / sum V = I_o / sum I within epsilon; then all scales are raised
// together while the shares hold, for a higher sum of absolute visibilities. Stops on
// convergence, the iteration cap, or when the residual stops improving (scales at their
// bounds, 1e-4..1e4), and says which. Objects that cannot be seen at all (off
// screen, no samples) are reported as unreachable and left out of the balance; all importances
// zero leaves the scales unchanged.
#pragma once

#include <string>
#include <vector>

#include "idv/importance/Renderer.h"

namespace idv::importance {

struct BalanceReport {
  bool converged = false;
  std::string
      stop_reason;     ///< converged | iteration cap | no progress: ... | all importances are zero
  int iterations = 0;  ///< balancing renders
  int scale_up_steps = 0;  ///< accepted uniform scale-ups
  double residual = 0.0;   ///< max over objects of |share - target| at the end
  double epsilon = 0.0;
  double absolute_sum_balanced = 0.0;  ///< sum of visibilities when the shares first held
  double absolute_sum = 0.0;           ///< ... after the scale-up
  std::vector<double> scales;          ///< per object
  std::vector<double> targets;         ///< I_o / sum I over the reachable objects
  std::vector<double> shares;          ///< V_o / sum V at the end
  std::vector<std::string> unreachable;
  bool warm_start = false;  ///< started from a previous balance's scales
  double ms = 0.0;
};

/// Balances `renderer`'s opacity scales (Renderer::setOpacityScales) for `camera` (the scene's
/// when null), with the scene's vpimc_* effects. The renderer keeps the final scales.
/// Visibility depends on the view, so a moved camera needs a new balance: `previous` (the
/// report of the last balance of the same scene) warm-starts it from its scales and its
/// reachable objects, without the per-object renders and the scale-up of a cold start; when
/// a warm start from a converged balance does not converge, a cold start follows.
BalanceReport balanceVisibility(Renderer& renderer, const Camera* camera = nullptr, int threads = 2,
                                const BalanceReport* previous = nullptr);

}  // namespace idv::importance
