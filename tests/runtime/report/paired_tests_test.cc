// The statistics of claims against values obtained by independent means: SciPy's, closed
// forms of special cases, printed tables, a numerical integration of the t density, hand
// enumeration and a brute-force enumeration of sign patterns. Each constant says where it
// comes from.
#include "runtime/report/paired_tests.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace srl::runtime {
namespace {

// P(|T| >= |t|) by composite Simpson integration of the t density in long double, after the
// substitution x = |t| + u / (1 - u) that maps the tail [|t|, inf) onto u in [0, 1).
double IntegratedTwoSidedP(double t, double dof) {
  const long double nu = dof;
  const long double log_c = std::lgamma((dof + 1) / 2) - std::lgamma(dof / 2) -
                            0.5L * std::log(nu * std::numbers::pi_v<long double>);
  const auto integrand = [&](long double u) -> long double {
    if (u >= 1.0L) return 0.0L;
    const long double x = std::abs(t) + u / (1.0L - u);
    const long double density = std::exp(log_c - (nu + 1) / 2 * std::log1p(x * x / nu));
    return density / ((1.0L - u) * (1.0L - u));
  };
  const int intervals = 200000;  // even
  const long double h = 1.0L / intervals;
  long double sum = integrand(0.0L) + integrand(1.0L);
  for (int i = 1; i < intervals; ++i) sum += (i % 2 ? 4.0L : 2.0L) * integrand(i * h);
  return static_cast<double>(2.0L * sum * h / 3.0L);
}

TEST(PairedTestsTest, IncompleteBetaMatchesClosedForms) {
  // I_x(1, 1) = x, I_x(a, 1) = x^a, I_x(1, b) = 1 - (1 - x)^b, I_{1/2}(a, a) = 1/2.
  for (double x : {0.0, 0.01, 0.3, 0.5, 0.77, 0.999, 1.0}) {
    EXPECT_NEAR(RegularizedIncompleteBeta(1, 1, x), x, 1e-14);
    EXPECT_NEAR(RegularizedIncompleteBeta(3.5, 1, x), std::pow(x, 3.5), 1e-14);
    EXPECT_NEAR(RegularizedIncompleteBeta(1, 2.25, x), 1 - std::pow(1 - x, 2.25), 1e-14);
  }
  for (double a : {0.5, 2.0, 7.0, 40.0})
    EXPECT_NEAR(RegularizedIncompleteBeta(a, a, 0.5), 0.5, 1e-13);
  EXPECT_THROW(RegularizedIncompleteBeta(0, 1, 0.5), std::invalid_argument);
  EXPECT_THROW(RegularizedIncompleteBeta(1, 1, 1.5), std::invalid_argument);
}

TEST(PairedTestsTest, StudentPMatchesClosedFormsForOneAndTwoDegrees) {
  // 1 dof is the Cauchy distribution: p = 1 - 2 atan(|t|) / pi. 2 dof: p = 1 - |t| /
  // sqrt(2 + t^2) (both from integrating the density by hand).
  for (double t : {0.0, 0.3, 1.0, 2.5, -4.0, 12.706, 100.0}) {
    EXPECT_NEAR(StudentTwoSidedP(t, 1), 1 - 2 * std::atan(std::abs(t)) / std::numbers::pi, 1e-13);
    EXPECT_NEAR(StudentTwoSidedP(t, 2), 1 - std::abs(t) / std::sqrt(2 + t * t), 1e-13);
  }
}

TEST(PairedTestsTest, StudentPMatchesPrintedCriticalValues) {
  // Two-sided critical values of Student's t as the usual printed tables give them (three
  // decimals; 1.645 is the normal's): the p of the rounded value is within 1e-4 of the level.
  EXPECT_NEAR(StudentTwoSidedP(12.706, 1), 0.05, 1e-4);
  EXPECT_NEAR(StudentTwoSidedP(2.776, 4), 0.05, 1e-4);
  EXPECT_NEAR(StudentTwoSidedP(4.604, 4), 0.01, 1e-4);
  EXPECT_NEAR(StudentTwoSidedP(2.262, 9), 0.05, 1e-4);
  EXPECT_NEAR(StudentTwoSidedP(3.250, 9), 0.01, 1e-4);
  EXPECT_NEAR(StudentTwoSidedP(2.045, 29), 0.05, 1e-4);
  EXPECT_NEAR(StudentTwoSidedP(1.645, 1e7), 0.10, 1e-4);  // the normal limit
  EXPECT_EQ(StudentTwoSidedP(INFINITY, 4), 0.0);
  EXPECT_THROW(StudentTwoSidedP(1.0, 0.0), std::invalid_argument);
}

TEST(PairedTestsTest, StudentPMatchesANumericalIntegrationOfTheDensity) {
  for (double dof : {3.0, 4.0, 7.5, 29.0}) {
    for (double t : {0.5, 2.1, -4.242640687119285, 6.0}) {
      SCOPED_TRACE(std::to_string(dof) + " dof, t = " + std::to_string(t));
      EXPECT_NEAR(StudentTwoSidedP(t, dof), IntegratedTwoSidedP(t, dof), 1e-10);
    }
  }
}

TEST(PairedTestsTest, PairedTTest) {
  // d = 1..5: mean 3, sample std sqrt(2.5), t = 3 / sqrt(2.5 / 5) = sqrt(18), 4 dof. The
  // t CDF with 4 dof has the closed form F(t) = 1/2 + 3/8 s (1 - s^2 / 12), s = t /
  // sqrt(1 + t^2 / 4) (the density integrated by hand; checked by the integration too).
  const double t = std::sqrt(18.0);
  const double s = t / std::sqrt(1 + t * t / 4);
  const double p = 2 * (1 - (0.5 + 3.0 / 8.0 * s * (1 - s * s / 12)));
  EXPECT_NEAR(PairedTTestP({1, 2, 3, 4, 5}), p, 1e-12);
  EXPECT_NEAR(PairedTTestP({1, 2, 3, 4, 5}), IntegratedTwoSidedP(t, 4), 1e-10);
  EXPECT_NEAR(PairedTTestP({-1, -2, -3, -4, -5}), p, 1e-12);  // symmetric
  EXPECT_EQ(PairedTTestP({2, 2, 2}), 0.0);                    // std 0: t infinite
  EXPECT_EQ(PairedTTestP({0, 0, 0}), 1.0);
  EXPECT_TRUE(std::isnan(PairedTTestP({1})));
  EXPECT_TRUE(std::isnan(PairedTTestP({})));
}

// SciPy 1.10.1 (Debian 12's python3-scipy), no ties and no zero differences:
//   python3 -c "import scipy.stats as st; d = [...]; print(repr(st.ttest_1samp(d, 0.0).pvalue),
//               repr(st.wilcoxon(d, method='exact').pvalue))"
TEST(PairedTestsTest, BothTestsMatchSciPy) {
  struct Case {
    std::vector<double> d;
    double t_p, wilcoxon_p;
  };
  const std::vector<Case> cases = {
      {{2.1, -0.4, 3.3, 1.7, -1.2, 4.8, 0.9, 2.6, -0.7, 3.9}, 0.026727938094107874, 0.037109375},
      {{-3.1, -0.2, -5.5, 1.4, -2.2, -4.0, -0.9, 0.6}, 0.07800688965593398, 0.109375},
      {{12.5, 30.1, -7.3, 22.8, 18.4}, 0.07324740893012793, 0.125},
  };
  for (const Case& c : cases) {
    EXPECT_NEAR(PairedTTestP(c.d), c.t_p, 1e-12 * c.t_p);
    EXPECT_NEAR(WilcoxonSignedRankP(c.d), c.wilcoxon_p, 1e-15);
  }
}

TEST(PairedTestsTest, WilcoxonByHandEnumeration) {
  // n = 5, ranks 1..5, 32 equally likely sign patterns.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRankP({1, 2, 3, 4, 5}), 2.0 / 32);  // only W+ = 15
  EXPECT_DOUBLE_EQ(WilcoxonSignedRankP({-1, -2, -3, -4, -5}), 2.0 / 32);
  EXPECT_DOUBLE_EQ(WilcoxonSignedRankP({-1, 2, 3, 4, 5}), 4.0 / 32);  // W- in {0, 1}
  // W- = 5: the subsets of {1..5} with sum <= 5 are {}, 1, 2, 3, 4, 5, 12, 13, 14, 23.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRankP({1, 2, 3, 4, -5}), 20.0 / 32);
  // Zero differences are dropped: n = 5 again.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRankP({0, 1, 0, 2, 3, 4, 5}), 2.0 / 32);
  EXPECT_EQ(WilcoxonSignedRankP({0, 0}), 1.0);
  EXPECT_EQ(WilcoxonSignedRankP({}), 1.0);
  EXPECT_EQ(WilcoxonSignedRankP({7}), 1.0);  // W+ = 1 of {0, 1}: 2 min(1/2, 1) = 1
}

TEST(PairedTestsTest, WilcoxonWithTiesByHandEnumeration) {
  // |d| = 1, 2, 2, 2: ranks 1 and 3, 3, 3; W+ = 9 needs all three 3s positive (1/8), and
  // P(W+ <= 9) = 1 - P(W+ = 10) = 15/16: p = 2/8.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRankP({2, 2, 2, -1}), 0.25);
  // Three ranks of 2: W+ = 4 has P(W+ >= 4) = 4/8 and P(W+ <= 4) = 7/8: p = 1.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRankP({1, 1, -1}), 1.0);
}

// The exact p by listing all 2^n sign patterns, with ranks counted directly:
// rank_i = #{|d_j| < |d_i|} + (#{|d_j| = |d_i|} + 1) / 2.
double BruteForceWilcoxon(const std::vector<double>& d) {
  const size_t n = d.size();
  std::vector<double> rank(n);
  double observed = 0;
  for (size_t i = 0; i < n; ++i) {
    int below = 0, equal = 0;
    for (size_t j = 0; j < n; ++j) {
      below += std::abs(d[j]) < std::abs(d[i]);
      equal += std::abs(d[j]) == std::abs(d[i]);
    }
    rank[i] = below + (equal + 1) / 2.0;
    if (d[i] > 0) observed += rank[i];
  }
  double lower = 0, upper = 0;
  for (unsigned pattern = 0; pattern < (1u << n); ++pattern) {
    double w = 0;
    for (size_t i = 0; i < n; ++i)
      if (pattern & (1u << i)) w += rank[i];
    lower += w <= observed + 1e-9;
    upper += w >= observed - 1e-9;
  }
  return std::min(1.0, 2 * std::min(lower, upper) / (1u << n));
}

TEST(PairedTestsTest, WilcoxonMatchesABruteForceEnumeration) {
  const std::vector<std::vector<double>> cases = {
      {3.1, -0.4, 2.2, 5.0, 1.7, -2.2, 0.9, 4.4, -1.1, 2.2, 6.3, 0.5},
      {-5.5, 1.0, 1.0, -1.0, 2.5, 3.0, -3.0, 0.25, 7.0, 7.0, -7.0, 1.5, 2.0},
      {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, -1.1, 1.2, 1.3, 1.4},
  };
  for (const std::vector<double>& d : cases) {
    EXPECT_NEAR(WilcoxonSignedRankP(d), BruteForceWilcoxon(d), 1e-12);
  }
}

TEST(PairedTestsTest, WilcoxonIsExactForManySeeds) {
  // All 30 positive: only the all-positive pattern reaches W+ = 465, so p = 2 / 2^30.
  std::vector<double> d;
  for (int i = 1; i <= 30; ++i) d.push_back(i * 0.5);
  EXPECT_NEAR(WilcoxonSignedRankP(d), 2.0 / std::pow(2.0, 30), 1e-22);
}

TEST(PairedTestsTest, ComparePairedGathersBothTests) {
  const PairedTest test = ComparePaired({1, 2, 3, 4, 5});
  EXPECT_EQ(test.n, 5);
  EXPECT_DOUBLE_EQ(test.mean, 3.0);
  EXPECT_DOUBLE_EQ(test.std, std::sqrt(2.5));
  EXPECT_DOUBLE_EQ(test.t_p, PairedTTestP({1, 2, 3, 4, 5}));
  EXPECT_DOUBLE_EQ(test.wilcoxon_p, 0.0625);
  const PairedTest none = ComparePaired({});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.t_p));
  EXPECT_TRUE(std::isnan(none.wilcoxon_p));
  EXPECT_THROW(ComparePaired({1.0, NAN}), std::invalid_argument);
}

}  // namespace
}  // namespace srl::runtime
