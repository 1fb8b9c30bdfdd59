#include "runtime/run/policy_diagnostics.h"

#include <cmath>
#include <limits>

namespace srl::runtime {

PolicyDiagnostics DiagnosePolicy(const Policy& policy, const Eigen::MatrixXd& window_x,
                                 const Eigen::MatrixXd& sampled,
                                 const Eigen::VectorXd& action_limit,
                                 const learn::PolicyAnchor& previous) {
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
  out.kl_from_previous = learn::MeanKlFrom(policy, previous);
  return out;
}

}  // namespace srl::runtime
