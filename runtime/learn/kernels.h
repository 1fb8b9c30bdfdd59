// Squared-exponential kernels on batches of feature rows, and the median rule that sets
// their bandwidths. Every routine is deterministic: randomness comes only from the seed given.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace srl::runtime::learn {

/// How the feature dimensions of a state representation share bandwidths.
/// Empty `block_sizes`: one bandwidth per dimension, set on standardised data (latent, PCA).
/// Otherwise contiguous blocks of the given sizes (summing to the dimension) share one
/// bandwidth each and are not standardised (raw images: image block, difference block).
struct FeatureLayout {
  std::vector<int> block_sizes;

  bool is_blocked() const { return !block_sizes.empty(); }
  /// Number of bandwidth groups: blocks, or `dimension` when not blocked.
  int group_count(int dimension) const;
  /// Group of each dimension (0..group_count-1).
  std::vector<int> GroupOfDimension(int dimension) const;
};

/// Squared distances sum_d (x_d - y_d)^2 / l_d^2 between rows of X (n x d) and Y (m x d),
/// through one matrix product after scaling: ||x||^2 + ||y||^2 - 2 x.y, clamped at 0.
Eigen::MatrixXd ScaledSquaredDistances(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y,
                                       const Eigen::VectorXd& lengths);

/// K(X, Y)_ij = exp(-1/2 sum_d (x_id - y_jd)^2 / l_d^2).
Eigen::MatrixXd GaussianKernel(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y,
                               const Eigen::VectorXd& lengths);

/// Product state-action kernel k_s((x,a),(y,b)) = k(x,y; l_state) * k(a,b; l_action).
Eigen::MatrixXd StateActionKernel(const Eigen::MatrixXd& x, const Eigen::MatrixXd& a,
                                  const Eigen::MatrixXd& y, const Eigen::MatrixXd& b,
                                  const Eigen::VectorXd& state_lengths,
                                  const Eigen::VectorXd& action_lengths);

/// Per-dimension bandwidths from per-group ones (group g's value on each of its dimensions).
Eigen::VectorXd ExpandGroupLengths(const FeatureLayout& layout, int dimension,
                                   const Eigen::VectorXd& group_lengths);

/// Median rule (docs/algorithms.md 3.1) on a seeded random subset of at most `max_points` rows:
/// unblocked: l_d = scale * median_{i<j} |x_id - x_jd| (equal to scale * std_d times the
/// median on z-scored data, since the median of absolute differences is scale-equivariant);
/// blocked: l_b = scale * median_{i<j} ||x_ib - x_jb||_2 on the raw values.
/// Zero medians (constant dimensions) fall back to the dimension's std, then to 1.
/// Returns one value per group.
Eigen::VectorXd MedianRuleGroupLengths(const Eigen::MatrixXd& x, const FeatureLayout& layout,
                                       double scale, uint64_t seed, int max_points = 1000);

/// Row indices of a seeded random subset of size min(count, n), in increasing order.
std::vector<int> SeededSubset(int n, int count, uint64_t seed);

/// Rows of `x` at `rows`.
Eigen::MatrixXd SelectRows(const Eigen::MatrixXd& x, const std::vector<int>& rows);

}  // namespace srl::runtime::learn
