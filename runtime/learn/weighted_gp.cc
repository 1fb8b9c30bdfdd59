#include "runtime/learn/weighted_gp.h"

#include <string>
#include <vector>

#include "runtime/core/errors.h"
#include "runtime/learn/kernels.h"

namespace srl::runtime::learn {

WeightedGp::WeightedGp(const Eigen::MatrixXd& x, const Eigen::MatrixXd& actions,
                       const Eigen::VectorXd& weights, const Eigen::VectorXd& lengths,
                       double prior_std, double noise_std)
    : lengths_(lengths), prior_var_(prior_std * prior_std), noise_var_(noise_std * noise_std) {
  std::vector<int> kept;
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    if (weights[i] > 0.0) kept.push_back(static_cast<int>(i));
  x_ = SelectRows(x, kept);
  const Eigen::MatrixXd a = SelectRows(actions, kept);
  Eigen::MatrixXd c = prior_var_ * GaussianKernel(x_, x_, lengths_);
  for (size_t i = 0; i < kept.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    c(r, r) += noise_var_ / weights[kept[i]];
  }
  factor_.compute(c);
  if (factor_.info() != Eigen::Success) {
    throw NumericalError("learn.policy", "weighted GP covariance is not positive definite (" +
                                             std::to_string(kept.size()) + " samples)");
  }
  solved_ = factor_.solve(a);
}

Eigen::MatrixXd WeightedGp::CrossCovariance(const Eigen::MatrixXd& x) const {
  return prior_var_ * GaussianKernel(x_, x, lengths_);
}

Eigen::MatrixXd WeightedGp::Mean(const Eigen::MatrixXd& x) const {
  return CrossCovariance(x).transpose() * solved_;
}

Eigen::VectorXd WeightedGp::Variance(const Eigen::MatrixXd& x) const {
  const Eigen::MatrixXd half = factor_.matrixL().solve(CrossCovariance(x));
  return (noise_var_ + prior_var_ - half.colwise().squaredNorm().array()).matrix().transpose();
}

}  // namespace srl::runtime::learn
