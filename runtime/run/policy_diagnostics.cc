#include "runtime/run/policy_diagnostics.h"

#include <cmath>
#include <limits>

namespace srl::runtime {

Eigen::VectorXd GaussianKl(const Eigen::MatrixXd& m1, const Eigen::MatrixXd& s1,
                           const Eigen::MatrixXd& m0, const Eigen::MatrixXd& s0) {
  const Eigen::ArrayXXd ratio = (s1.array() / s0.array()).square();
  const Eigen::ArrayXXd shift = ((m1 - m0).array() / s0.array()).square();
  return (0.5 * (ratio + shift - 1.0 - ratio.log())).rowwise().sum().matrix();
}

PolicyDiagnostics DiagnosePolicy(const Policy& policy, const Eigen::MatrixXd& window_x,
                                 const Eigen::MatrixXd& sampled,
                                 const Eigen::VectorXd& action_limit,
                                 const Eigen::MatrixXd& previous_x,
                                 const Eigen::MatrixXd& previous_mean,
                                 const Eigen::MatrixXd& previous_std) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  PolicyDiagnostics out{kNan, kNan, kNan, kNan, kNan};
  Eigen::MatrixXd mean, spread;
  if (window_x.rows() > 0 && policy.Distribution(window_x, &mean, &spread)) {
    out.std_mean = spread.col(0).mean();
    out.std_min = spread.col(0).minCoeff();
    out.std_max = spread.col(0).maxCoeff();
  }
  if (sampled.rows() > 0 && sampled.cols() == action_limit.size()) {
    Eigen::Index hits = 0;
    for (Eigen::Index i = 0; i < sampled.rows(); ++i) {
      hits += ((sampled.row(i).transpose().cwiseAbs() - action_limit).array() >= 0.0).any();
    }
    out.at_limit = static_cast<double>(hits) / static_cast<double>(sampled.rows());
  }
  if (previous_x.rows() > 0 && previous_mean.rows() == previous_x.rows() &&
      policy.Distribution(previous_x, &mean, &spread)) {
    out.kl_from_previous = GaussianKl(mean, spread, previous_mean, previous_std).mean();
  }
  return out;
}

}  // namespace srl::runtime
