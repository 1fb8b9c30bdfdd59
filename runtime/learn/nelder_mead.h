// A small deterministic Nelder-Mead simplex minimiser, used in log space for the
// hyper-parameters of the embedding and of the policy.
#pragma once

#include <Eigen/Core>
#include <functional>

namespace srl::runtime::learn {

struct NelderMeadOptions {
  int max_evaluations = 150;
  /// Edge of the initial simplex along each coordinate.
  double initial_step = 0.5;
  /// Stop when the spread of simplex values is below value_tolerance * max(1, |best value|)
  /// and the simplex diameter (max-norm) is below point_tolerance.
  double value_tolerance = 1e-6;
  double point_tolerance = 1e-3;
};

struct NelderMeadResult {
  Eigen::VectorXd point;
  double value = 0.0;
  int evaluations = 0;
};

/// Minimises `objective` from `start`. Non-finite objective values count as +infinity.
NelderMeadResult MinimiseNelderMead(const std::function<double(const Eigen::VectorXd&)>& objective,
                                    const Eigen::VectorXd& start,
                                    const NelderMeadOptions& options = {});

}  // namespace srl::runtime::learn
