// What one policy update did to exploration, measured on the learner's data window: the new
// policy's noise and predictive std, how often the sampled actions hit the limit, and the KL
// from the policy that collected the latest roll-outs (docs/learner.md, "Diagnostics").
#pragma once

#include <Eigen/Core>

#include "runtime/core/component.h"
#include "runtime/learn/policy_step.h"

namespace srl::runtime {

struct PolicyDiagnostics {
  /// Predictive std of the new policy over the window's states (first action dimension:
  /// every dimension has the same std).
  double std_mean = 0.0;
  double std_min = 0.0;
  double std_max = 0.0;
  /// Fraction of the window's transitions whose sampled action lies at or beyond the limit
  /// in some dimension (what the world clipped).
  double at_limit = 0.0;
  /// Mean over the states visited by the previous policy of KL(new || previous), summed over
  /// action dimensions; NaN when either policy is not Gaussian or there are no such states.
  double kl_from_previous = 0.0;
};

/// `window_x`, `sampled`: the window's features and sampled actions. `previous`: the states
/// the previous policy visited and its distribution there (Rollout::policy_mean/std), possibly
/// empty.
PolicyDiagnostics DiagnosePolicy(const Policy& policy, const Eigen::MatrixXd& window_x,
                                 const Eigen::MatrixXd& sampled,
                                 const Eigen::VectorXd& action_limit,
                                 const learn::PolicyAnchor& previous);

}  // namespace srl::runtime
