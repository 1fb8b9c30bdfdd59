// Internal to runtime/learn: the dual restricted to alpha = V beta for an orthonormal basis V of
// (nearly) the row space of the Bellman-error matrix D. Then D alpha = (D V) beta and
// ||alpha|| = ||beta||, so the restricted dual is a dual of the same form on D V (n x r) with
// the same ridge, and with r << m every Ipopt iteration is cheap (docs/learner.md, "Dual").
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace srl::runtime::learn::internal {

struct RowSpaceBasis {
  Eigen::MatrixXd v;   ///< m x r, orthonormal columns
  Eigen::MatrixXd dv;  ///< n x r, D v
  /// Singular values of D on span(v), descending (r), and the largest one dropped by the
  /// truncation (0 when none was).
  Eigen::VectorXd singular_values;
  double largest_dropped = 0.0;
  /// Width of the random range finder that captured the spectrum.
  int sketch_width = 0;
};

/// Leading right singular vectors of D down to singular value relative_tolerance * s_1, by a
/// randomised range finder (two power iterations, a fixed seed, so deterministic) whose width
/// starts at `initial_width` and doubles until its smallest singular value falls below the
/// tolerance or it spans all min(n, m) directions.
RowSpaceBasis ComputeRowSpaceBasis(const Eigen::MatrixXd& d, double relative_tolerance,
                                   int initial_width, int power_iterations);

/// Appends the unit vector of `direction`'s part orthogonal to basis.v (if that part is not
/// negligible) and the matching column of D v. Returns whether a column was added.
bool ExtendRowSpaceBasis(const Eigen::MatrixXd& d, const Eigen::VectorXd& direction,
                         RowSpaceBasis& basis);

}  // namespace srl::runtime::learn::internal
