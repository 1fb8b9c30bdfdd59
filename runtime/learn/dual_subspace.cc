#include "runtime/learn/dual_subspace.h"

#include <Eigen/QR>
#include <Eigen/Eigenvalues>
#include <algorithm>

#include "runtime/core/random.h"

namespace srl::runtime::learn::internal {
namespace {

// Orthonormal basis of the columns of y (thin Householder QR).
Eigen::MatrixXd Orthonormal(const Eigen::MatrixXd& y) {
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(y);
  return qr.householderQ() * Eigen::MatrixXd::Identity(y.rows(), y.cols());
}

}  // namespace

RowSpaceBasis ComputeRowSpaceBasis(const Eigen::MatrixXd& d, double relative_tolerance,
                                   int initial_width, int power_iterations) {
  const Eigen::Index n = d.rows(), m = d.cols();
  const Eigen::Index full = std::min(n, m);
  Eigen::Index width = std::clamp<Eigen::Index>(initial_width, 1, full);
  Rng rng(0x5eedba5e);  // fixed: the basis is a function of D alone
  for (;;) {
    Eigen::MatrixXd omega(n, width);
    for (Eigen::Index i = 0; i < omega.size(); ++i) omega.data()[i] = Normal(rng, 0.0, 1.0);
    // Range of D^T, sharpened by two power iterations (D^T D)^2 D^T omega, re-orthonormalised
    // between products so that small singular directions are not lost to rounding.
    Eigen::MatrixXd q = Orthonormal(d.transpose() * omega);
    for (int power = 0; power < power_iterations; ++power) {
      const Eigen::MatrixXd left = Orthonormal(d * q);
      q = Orthonormal(d.transpose() * left);
    }
    const Eigen::MatrixXd w = d * q;  // n x width
    // Right singular vectors of W from its Gram matrix: W^T W = Z S^2 Z^T. Squaring loses the
    // singular values below about 1e-8 s_1 in rounding, which only blurs which of the smallest
    // directions are kept; V = Q Z stays orthonormal and D V = W Z exact, so the restriction
    // is exact on whatever span is kept, and the gap bound of the solve checks what is lost.
    Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(width, width);
    gram.selfadjointView<Eigen::Lower>().rankUpdate(w.transpose());
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram);
    // Descending order, singular values clamped at 0 (rounding makes tiny eigenvalues negative).
    const Eigen::VectorXd s = eig.eigenvalues().reverse().cwiseMax(0.0).cwiseSqrt();
    const Eigen::MatrixXd z = eig.eigenvectors().rowwise().reverse();
    const double cut = relative_tolerance * std::max(s[0], 1e-300);
    if (width < full && s[width - 1] > cut) {
      width = std::min(2 * width, full);
      continue;
    }
    Eigen::Index r = 0;
    while (r < width && s[r] > cut) ++r;
    r = std::max<Eigen::Index>(r, 1);
    RowSpaceBasis out;
    out.v = q * z.leftCols(r);
    out.dv = w * z.leftCols(r);
    out.singular_values = s.head(r);
    out.largest_dropped = r < width ? s[r] : 0.0;
    out.sketch_width = static_cast<int>(width);
    return out;
  }
}

bool ExtendRowSpaceBasis(const Eigen::MatrixXd& d, const Eigen::VectorXd& direction,
                         RowSpaceBasis& basis) {
  Eigen::VectorXd u = direction;
  // Two rounds of Gram-Schmidt against the basis keep the new column orthogonal to rounding.
  for (int round = 0; round < 2; ++round) u -= basis.v * (basis.v.transpose() * u);
  const double norm = u.norm();
  if (!(norm > 1e-10 * std::max(direction.norm(), 1e-300))) return false;
  u /= norm;
  const Eigen::Index r = basis.v.cols();
  basis.v.conservativeResize(Eigen::NoChange, r + 1);
  basis.v.col(r) = u;
  basis.dv.conservativeResize(Eigen::NoChange, r + 1);
  basis.dv.col(r) = d * u;
  return true;
}

}  // namespace srl::runtime::learn::internal
