#include "runtime/learn/kernels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "runtime/core/random.h"

namespace srl::runtime::learn {
namespace {

Eigen::MatrixXd RandomMatrix(uint64_t seed, int rows, int cols, double scale = 1.0) {
  Rng rng(seed);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) m(i, j) = Normal(rng, 0.0, scale);
  }
  return m;
}

double BruteMedian(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

TEST(KernelsTest, GaussianKernelMatchesDirectSum) {
  const Eigen::MatrixXd x = RandomMatrix(1, 7, 3), y = RandomMatrix(2, 5, 3);
  const Eigen::Vector3d l(0.5, 1.0, 2.0);
  const Eigen::MatrixXd k = GaussianKernel(x, y, l);
  for (int i = 0; i < 7; ++i) {
    for (int j = 0; j < 5; ++j) {
      double s = 0.0;
      for (int d = 0; d < 3; ++d) s += std::pow((x(i, d) - y(j, d)) / l[d], 2);
      EXPECT_NEAR(k(i, j), std::exp(-0.5 * s), 1e-13);
    }
  }
}

TEST(KernelsTest, DistancesAreClampedAtZero) {
  const Eigen::MatrixXd x = RandomMatrix(3, 20, 4, 100.0);
  const Eigen::MatrixXd dist = ScaledSquaredDistances(x, x, Eigen::VectorXd::Constant(4, 0.01));
  EXPECT_GE(dist.minCoeff(), 0.0);
  const Eigen::MatrixXd k = GaussianKernel(x, x, Eigen::VectorXd::Constant(4, 0.01));
  EXPECT_LE(k.maxCoeff(), 1.0);
  EXPECT_GT(k.diagonal().minCoeff(), 0.99);
}

TEST(KernelsTest, StateActionKernelIsProduct) {
  const Eigen::MatrixXd x = RandomMatrix(4, 6, 2), a = RandomMatrix(5, 6, 1);
  const Eigen::MatrixXd y = RandomMatrix(6, 4, 2), b = RandomMatrix(7, 4, 1);
  const Eigen::Vector2d ls(0.7, 1.3);
  const Eigen::VectorXd la = Eigen::VectorXd::Constant(1, 0.4);
  const Eigen::MatrixXd expected = GaussianKernel(x, y, ls).cwiseProduct(GaussianKernel(a, b, la));
  EXPECT_LT((StateActionKernel(x, a, y, b, ls, la) - expected).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(KernelsTest, GroupLengthsExpandOverBlocks) {
  FeatureLayout layout{{2, 3}};
  EXPECT_EQ(layout.group_count(5), 2);
  const Eigen::VectorXd l = ExpandGroupLengths(layout, 5, Eigen::Vector2d(1.5, 4.0));
  EXPECT_EQ(l, (Eigen::VectorXd(5) << 1.5, 1.5, 4.0, 4.0, 4.0).finished());
  EXPECT_THROW(ExpandGroupLengths(FeatureLayout{{2, 2}}, 5, Eigen::Vector2d(1, 1)),
               std::invalid_argument);
}

TEST(KernelsTest, MedianRulePerDimensionIsMedianAbsoluteDifference) {
  const Eigen::MatrixXd x = RandomMatrix(8, 41, 2);
  const Eigen::VectorXd l = MedianRuleGroupLengths(x, FeatureLayout{}, 2.0, 1);
  for (int d = 0; d < 2; ++d) {
    std::vector<double> diffs;
    for (int i = 0; i < 41; ++i) {
      for (int j = i + 1; j < 41; ++j) diffs.push_back(std::abs(x(i, d) - x(j, d)));
    }
    EXPECT_NEAR(l[d], 2.0 * BruteMedian(diffs), 1e-14);
  }
}

TEST(KernelsTest, MedianRuleIsScaleEquivariantPerDimension) {
  Eigen::MatrixXd x = RandomMatrix(9, 30, 2);
  const Eigen::VectorXd before = MedianRuleGroupLengths(x, FeatureLayout{}, 1.0, 1);
  x.col(1) *= 10.0;
  const Eigen::VectorXd after = MedianRuleGroupLengths(x, FeatureLayout{}, 1.0, 1);
  EXPECT_NEAR(after[0], before[0], 1e-14);
  EXPECT_NEAR(after[1], 10.0 * before[1], 1e-12);
}

TEST(KernelsTest, MedianRuleBlocksUseEuclideanNorms) {
  const Eigen::MatrixXd x = RandomMatrix(10, 25, 5);
  const FeatureLayout layout{{3, 2}};
  const Eigen::VectorXd l = MedianRuleGroupLengths(x, layout, 1.0, 1);
  ASSERT_EQ(l.size(), 2);
  const int begin[2] = {0, 3}, size[2] = {3, 2};
  for (int b = 0; b < 2; ++b) {
    std::vector<double> norms;
    for (int i = 0; i < 25; ++i) {
      for (int j = i + 1; j < 25; ++j) {
        norms.push_back((x.row(i) - x.row(j)).segment(begin[b], size[b]).norm());
      }
    }
    EXPECT_NEAR(l[b], BruteMedian(norms), 1e-12);
  }
}

TEST(KernelsTest, MedianRuleSubsetIsSeeded) {
  const Eigen::MatrixXd x = RandomMatrix(11, 1200, 1);
  const Eigen::VectorXd a = MedianRuleGroupLengths(x, FeatureLayout{}, 1.0, 5, 100);
  const Eigen::VectorXd b = MedianRuleGroupLengths(x, FeatureLayout{}, 1.0, 5, 100);
  const Eigen::VectorXd c = MedianRuleGroupLengths(x, FeatureLayout{}, 1.0, 6, 100);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // Median |x_i - x_j| of N(0, 1) samples: sqrt(2) * 0.6745.
  EXPECT_NEAR(MedianRuleGroupLengths(x, FeatureLayout{}, 1.0, 5)[0], 0.954, 0.06);
}

TEST(KernelsTest, ConstantDimensionFallsBackToOne) {
  Eigen::MatrixXd x = RandomMatrix(12, 10, 2);
  x.col(0).setConstant(3.0);
  EXPECT_EQ(MedianRuleGroupLengths(x, FeatureLayout{}, 1.0, 1)[0], 1.0);
}

TEST(KernelsTest, SeededSubsetIsSortedAndDistinct) {
  const std::vector<int> s = SeededSubset(100, 30, 4);
  ASSERT_EQ(s.size(), 30u);
  EXPECT_TRUE(std::is_sorted(s.begin(), s.end()));
  EXPECT_EQ(std::adjacent_find(s.begin(), s.end()), s.end());
  EXPECT_EQ(SeededSubset(10, 30, 4).size(), 10u);
}

}  // namespace
}  // namespace srl::runtime::learn
