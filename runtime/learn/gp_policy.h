// The exact weighted Gaussian-process policy (learner key policy = gp): the GP that the RFF
// policy approximates (weighted_gp.h), used to act. It conditions on every window sample
// (one n x n Cholesky per update) and costs O(n) per action for the mean and O(n^2) for the
// variance, against O(F) and O(F^2) for the RFF policy.
#pragma once

#include <Eigen/Core>
#include <span>

#include "runtime/learn/rff_policy.h"
#include "runtime/learn/weighted_gp.h"

namespace srl::runtime::learn {

/// pi(a|x) = N(m(x), v(x)) per action dimension with the weighted GP's predictive mean and
/// variance; with bound_mean, m(x) is clipped to the action limit before the draw (as for
/// RffPolicy).
class GpPolicy : public GaussianPolicy {
 public:
  GpPolicy(WeightedGp gp, int input_size, int action_size, Eigen::VectorXd action_limit,
           bool bound_mean = false);

  int action_size() const override { return action_size_; }
  /// The mean, or with explore a draw N(m, v) per dimension, row i from rngs[i] only.
  /// @throws std::invalid_argument on a wrong feature width or fewer rngs than rows.
  Eigen::MatrixXd Act(const Eigen::MatrixXd& features, std::span<Rng> rngs,
                      bool explore) const override;
  bool Distribution(const Eigen::MatrixXd& features, Eigen::MatrixXd* mean,
                    Eigen::MatrixXd* std) const override;
  Eigen::MatrixXd Mean(const Eigen::MatrixXd& features) const override;
  Eigen::VectorXd Variance(const Eigen::MatrixXd& features) const override;

 private:
  WeightedGp gp_;
  int input_size_;
  int action_size_;
  Eigen::VectorXd action_limit_;
  bool bound_mean_;
};

/// How far a Gaussian policy is from a reference (the RFF policy from the exact GP policy it
/// stands for), on up to `max_rows` rows of `x` (every k-th row): the mean over rows and action
/// dimensions of |m(x) - m_ref(x)| / sigma_n, and the mean of sqrt(v(x) / v_ref(x)).
struct GpGap {
  double mean_gap = 0.0;
  double std_ratio = 1.0;
};
GpGap ComparePolicies(const GaussianPolicy& policy, const GaussianPolicy& reference,
                      const Eigen::MatrixXd& x, double noise_std, int max_rows = 300);

}  // namespace srl::runtime::learn
