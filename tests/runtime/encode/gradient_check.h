// Central finite differences for the gradient tests (double precision).
#pragma once

#include <Eigen/Core>
#include <functional>

#include "runtime/core/random.h"

namespace srl::runtime::encode::testing {

/// d f / d x_i by (f(x + h e_i) - f(x - h e_i)) / 2h for every i.
inline Eigen::VectorXd NumericalGradient(const std::function<double(const Eigen::VectorXd&)>& f,
                                         Eigen::VectorXd x, double h = 1e-6) {
  Eigen::VectorXd gradient(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double saved = x[i];
    x[i] = saved + h;
    const double plus = f(x);
    x[i] = saved - h;
    const double minus = f(x);
    x[i] = saved;
    gradient[i] = (plus - minus) / (2.0 * h);
  }
  return gradient;
}

/// |a - b| / max(|a|, |b|) in the 2-norm: the usual gradient-check figure.
inline double RelativeError(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double scale = std::max(a.norm(), b.norm());
  return scale == 0.0 ? 0.0 : (a - b).norm() / scale;
}

/// rows x cols standard normals from `rng`, column by column.
inline Eigen::MatrixXd NormalMatrix(Rng& rng, Eigen::Index rows, Eigen::Index cols,
                                    double stddev = 1.0) {
  Eigen::MatrixXd out(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) out(i, j) = Normal(rng, 0.0, stddev);
  }
  return out;
}

}  // namespace srl::runtime::encode::testing
