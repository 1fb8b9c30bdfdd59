// Internal to runtime/learn: the fall-back solver of the dual, a Levenberg-Marquardt damped
// Newton method on (eta, alpha) jointly (docs/algorithms.md 2.9 (c), docs/learner.md).
#pragma once

#include <Eigen/Core>
#include <string>

#include "runtime/learn/dual.h"

namespace srl::runtime::learn::internal {

struct NewtonDualOutcome {
  double eta = 0.0;
  Eigen::VectorXd alpha;
  /// The gradient's max norm fell below the tolerance.
  bool converged = false;
  int iterations = 0;  // accepted steps
  /// Stopped because g no longer decreased (see dual_newton.cc), not converged.
  bool stalled = false;
};

/// Minimises g from (eta, alpha) by steps (H + mu I) s = -grad with mu adapted to the ratio of
/// actual to predicted decrease (a trust region in all but name): where Newton's quadratic
/// model is poor, as along the near-unbounded directions of a small ridge, the steps shorten
/// towards gradient steps instead of being cut by a line search. eta stays in
/// [eta_min, eta_max]. Stops when max |grad| <= tolerance, after max_iterations steps, or when
/// ten steps in a row decrease g by less than 1e-10 (1 + |g|) in all.
NewtonDualOutcome RunDampedNewtonDual(const DualProblem& problem, double eta,
                                      Eigen::VectorXd alpha, double eta_min, double eta_max,
                                      double tolerance, int max_iterations);

}  // namespace srl::runtime::learn::internal
