#include "runtime/learn/kernels.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "runtime/core/random.h"

namespace srl::runtime::learn {
namespace {

double MedianOf(std::vector<double>& values) {
  if (values.empty()) return 0.0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  double lower = *std::max_element(values.begin(), values.begin() + mid);
  return 0.5 * (lower + upper);
}

double ColumnStd(const Eigen::MatrixXd& x, int column) {
  const Eigen::VectorXd c = x.col(column);
  if (c.size() < 2) return 0.0;
  const double mean = c.mean();
  return std::sqrt((c.array() - mean).square().sum() / static_cast<double>(c.size() - 1));
}

double PositiveOr(double value, double fallback) {
  return (value > 0.0 && std::isfinite(value)) ? value : fallback;
}

}  // namespace

int FeatureLayout::group_count(int dimension) const {
  return is_blocked() ? static_cast<int>(block_sizes.size()) : dimension;
}

std::vector<int> FeatureLayout::GroupOfDimension(int dimension) const {
  std::vector<int> group(dimension);
  if (!is_blocked()) {
    std::iota(group.begin(), group.end(), 0);
    return group;
  }
  int total = std::accumulate(block_sizes.begin(), block_sizes.end(), 0);
  if (total != dimension) {
    throw std::invalid_argument("learn.kernels: feature blocks sum to " + std::to_string(total) +
                                " but features have " + std::to_string(dimension) + " columns");
  }
  int d = 0;
  for (size_t b = 0; b < block_sizes.size(); ++b) {
    for (int k = 0; k < block_sizes[b]; ++k) group[d++] = static_cast<int>(b);
  }
  return group;
}

Eigen::MatrixXd ScaledSquaredDistances(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y,
                                       const Eigen::VectorXd& lengths) {
  if (x.cols() != y.cols() || x.cols() != lengths.size()) {
    throw std::invalid_argument("learn.kernels: distance between " + std::to_string(x.cols()) +
                                " and " + std::to_string(y.cols()) + " columns with " +
                                std::to_string(lengths.size()) + " bandwidths");
  }
  const Eigen::RowVectorXd inverse = lengths.cwiseInverse().transpose();
  const Eigen::MatrixXd xs = x.array().rowwise() * inverse.array();
  const Eigen::MatrixXd ys = y.array().rowwise() * inverse.array();
  const Eigen::VectorXd xx = xs.rowwise().squaredNorm();
  const Eigen::VectorXd yy = ys.rowwise().squaredNorm();
  Eigen::MatrixXd dist(x.rows(), y.rows());
  dist.noalias() = -2.0 * xs * ys.transpose();
  dist.colwise() += xx;
  dist.rowwise() += yy.transpose();
  return dist.cwiseMax(0.0);
}

Eigen::MatrixXd GaussianKernel(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y,
                               const Eigen::VectorXd& lengths) {
  return (-0.5 * ScaledSquaredDistances(x, y, lengths)).array().exp().matrix();
}

Eigen::MatrixXd StateActionKernel(const Eigen::MatrixXd& x, const Eigen::MatrixXd& a,
                                  const Eigen::MatrixXd& y, const Eigen::MatrixXd& b,
                                  const Eigen::VectorXd& state_lengths,
                                  const Eigen::VectorXd& action_lengths) {
  // A product of squared-exponential kernels is one kernel on the concatenated inputs.
  Eigen::MatrixXd xa(x.rows(), x.cols() + a.cols());
  xa << x, a;
  Eigen::MatrixXd yb(y.rows(), y.cols() + b.cols());
  yb << y, b;
  Eigen::VectorXd lengths(state_lengths.size() + action_lengths.size());
  lengths << state_lengths, action_lengths;
  return GaussianKernel(xa, yb, lengths);
}

Eigen::VectorXd ExpandGroupLengths(const FeatureLayout& layout, int dimension,
                                   const Eigen::VectorXd& group_lengths) {
  const std::vector<int> group = layout.GroupOfDimension(dimension);
  if (group_lengths.size() != layout.group_count(dimension)) {
    throw std::invalid_argument("learn.kernels: " + std::to_string(group_lengths.size()) +
                                " bandwidths for " + std::to_string(layout.group_count(dimension)) +
                                " groups");
  }
  Eigen::VectorXd lengths(dimension);
  for (int d = 0; d < dimension; ++d) lengths[d] = group_lengths[group[d]];
  return lengths;
}

std::vector<int> SeededSubset(int n, int count, uint64_t seed) {
  std::vector<int> index(n);
  std::iota(index.begin(), index.end(), 0);
  const int take = std::min(n, count);
  if (take == n) return index;
  Rng rng(seed);
  for (int i = 0; i < take; ++i) {  // partial Fisher-Yates
    const int j = static_cast<int>(UniformInt(rng, i, n - 1));
    std::swap(index[i], index[j]);
  }
  index.resize(take);
  std::sort(index.begin(), index.end());
  return index;
}

Eigen::MatrixXd SelectRows(const Eigen::MatrixXd& x, const std::vector<int>& rows) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), x.cols());
  for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = x.row(rows[i]);
  return out;
}

Eigen::VectorXd MedianRuleGroupLengths(const Eigen::MatrixXd& x, const FeatureLayout& layout,
                                       double scale, uint64_t seed, int max_points) {
  const int dimension = static_cast<int>(x.cols());
  const Eigen::MatrixXd sub =
      SelectRows(x, SeededSubset(static_cast<int>(x.rows()), max_points, seed));
  const Eigen::Index s = sub.rows();
  std::vector<double> pair_values;
  pair_values.reserve(static_cast<size_t>(s * (s - 1) / 2));
  Eigen::VectorXd lengths(layout.group_count(dimension));
  if (!layout.is_blocked()) {
    for (int d = 0; d < dimension; ++d) {
      pair_values.clear();
      for (Eigen::Index i = 0; i < s; ++i) {
        for (Eigen::Index j = i + 1; j < s; ++j)
          pair_values.push_back(std::abs(sub(i, d) - sub(j, d)));
      }
      const double fallback = PositiveOr(ColumnStd(sub, d), 1.0);
      lengths[d] = scale * PositiveOr(MedianOf(pair_values), fallback);
    }
    return lengths;
  }
  layout.GroupOfDimension(dimension);  // validates the block sizes
  int begin = 0;
  for (size_t b = 0; b < layout.block_sizes.size(); ++b) {
    const int size = layout.block_sizes[b];
    const Eigen::MatrixXd block = sub.middleCols(begin, size);
    const Eigen::MatrixXd dist = ScaledSquaredDistances(block, block, Eigen::VectorXd::Ones(size));
    pair_values.clear();
    for (Eigen::Index j = 0; j < s; ++j) {
      for (Eigen::Index i = 0; i < j; ++i) pair_values.push_back(std::sqrt(dist(i, j)));
    }
    lengths[static_cast<Eigen::Index>(b)] = scale * PositiveOr(MedianOf(pair_values), 1.0);
    begin += size;
  }
  return lengths;
}

}  // namespace srl::runtime::learn
