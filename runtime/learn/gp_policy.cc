#include "runtime/learn/gp_policy.h"

#include <utility>
#include <vector>

#include "runtime/learn/kernels.h"

namespace srl::runtime::learn {

GpPolicy::GpPolicy(WeightedGp gp, int input_size, int action_size, Eigen::VectorXd action_limit,
                   bool bound_mean)
    : gp_(std::move(gp)),
      input_size_(input_size),
      action_size_(action_size),
      action_limit_(std::move(action_limit)),
      bound_mean_(bound_mean) {}

Eigen::MatrixXd GpPolicy::Mean(const Eigen::MatrixXd& features) const {
  CheckPolicyRows(features, input_size_, {}, false);
  const Eigen::MatrixXd mean = gp_.Mean(features);
  return bound_mean_ ? ClipActions(mean, action_limit_) : mean;
}

Eigen::VectorXd GpPolicy::Variance(const Eigen::MatrixXd& features) const {
  CheckPolicyRows(features, input_size_, {}, false);
  return gp_.Variance(features);
}

Eigen::MatrixXd GpPolicy::Act(const Eigen::MatrixXd& features, std::span<Rng> rngs,
                              bool explore) const {
  CheckPolicyRows(features, input_size_, rngs, explore);
  const Eigen::MatrixXd mean = Mean(features);
  if (!explore) return mean;
  const Eigen::VectorXd row_std = Variance(features).array().sqrt().matrix();
  return DrawGaussian(mean, row_std, Eigen::VectorXd::Ones(mean.cols()), rngs);
}

bool GpPolicy::Distribution(const Eigen::MatrixXd& features, Eigen::MatrixXd* mean,
                            Eigen::MatrixXd* std) const {
  *mean = Mean(features);
  *std = Variance(features).array().sqrt().matrix().replicate(1, mean->cols());
  return true;
}

GpGap ComparePolicies(const GaussianPolicy& policy, const GaussianPolicy& reference,
                      const Eigen::MatrixXd& x, double noise_std, int max_rows) {
  GpGap out;
  if (x.rows() == 0 || max_rows < 1) return out;
  const Eigen::Index stride = (x.rows() + max_rows - 1) / max_rows;
  std::vector<int> rows;
  for (Eigen::Index i = 0; i < x.rows(); i += stride) rows.push_back(static_cast<int>(i));
  const Eigen::MatrixXd probe = SelectRows(x, rows);
  const Eigen::MatrixXd gap = policy.Mean(probe) - reference.Mean(probe);
  out.mean_gap = gap.cwiseAbs().mean() / noise_std;
  out.std_ratio = (policy.Variance(probe).array() / reference.Variance(probe).array()).sqrt().mean();
  return out;
}

}  // namespace srl::runtime::learn
