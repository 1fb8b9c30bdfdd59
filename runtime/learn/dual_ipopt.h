// Internal to runtime/learn: the Ipopt adapter of the dual (no Ipopt types here).
#pragma once

#include <Eigen/Core>
#include <string>

#include "runtime/learn/dual.h"

namespace srl::runtime::learn::internal {

struct IpoptDualOutcome {
  double eta = 0.0;
  Eigen::VectorXd alpha;
  std::string status;
  /// Solve_Succeeded or Solved_To_Acceptable_Level.
  bool converged = false;
  int iterations = 0;
};

/// One Ipopt solve of min g over (eta in [eta_min, eta_max], alpha) from (eta_start,
/// alpha_start), on eta or on log eta (options.log_eta).
IpoptDualOutcome RunIpoptDual(const DualProblem& problem, double eta_start,
                              const Eigen::VectorXd& alpha_start, double eta_min, double eta_max,
                              const DualSolverOptions& options);

}  // namespace srl::runtime::learn::internal
