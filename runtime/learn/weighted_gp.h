// The exact weighted Gaussian-process regression that the RFF policy approximates
// (docs/algorithms.md 4.2): prior f ~ GP(0, sigma_p^2 k(x, x'; l)) with the Gaussian kernel k,
// likelihood N(a_i | f(x_i), sigma_n^2 / w_i). With F random features the tempered Bayesian
// linear regression of rff_policy.h tends to it as F grows; this is the reference it is
// measured against (one n x n Cholesky).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace srl::runtime::learn {

class WeightedGp {
 public:
  /// Samples with w_i <= 0 are dropped (their likelihood is flat).
  /// @throws NumericalError("learn.policy") if the covariance is not positive definite.
  WeightedGp(const Eigen::MatrixXd& x, const Eigen::MatrixXd& actions,
             const Eigen::VectorXd& weights, const Eigen::VectorXd& lengths, double prior_std,
             double noise_std);

  /// Predictive mean (rows x k) and variance sigma_n^2 + sigma_p^2 - k_*^T C^{-1} k_* (rows)
  /// of the action at new states.
  Eigen::MatrixXd Mean(const Eigen::MatrixXd& x) const;
  Eigen::VectorXd Variance(const Eigen::MatrixXd& x) const;

 private:
  Eigen::MatrixXd CrossCovariance(const Eigen::MatrixXd& x) const;  // n x rows

  Eigen::MatrixXd x_;
  Eigen::VectorXd lengths_;
  double prior_var_;
  double noise_var_;
  Eigen::LLT<Eigen::MatrixXd> factor_;  // of C = sigma_p^2 K + sigma_n^2 W^{-1}
  Eigen::MatrixXd solved_;              // C^{-1} a
};

}  // namespace srl::runtime::learn
