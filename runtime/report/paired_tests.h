// Paired comparisons of two variants over seeds: the paired t-test and the exact Wilcoxon
// signed-rank test, both two-sided, with the special function the t distribution needs.
#pragma once

#include <vector>

namespace srl::runtime {

/// The regularised incomplete beta function I_x(a, b) for a, b > 0 and x in [0, 1]
/// (continued fraction, Numerical Recipes 6.4). @throws std::invalid_argument outside.
double RegularizedIncompleteBeta(double a, double b, double x);

/// P(|T| >= |t|) for Student's t with `dof` > 0 degrees of freedom: I_{dof/(dof+t^2)}(dof/2,
/// 1/2). 0 for infinite t. @throws std::invalid_argument for dof <= 0 or NaN t.
double StudentTwoSidedP(double t, double dof);

/// The paired t-test's two-sided p of differences d_i: t = mean / (std / sqrt(n)), n - 1
/// degrees of freedom. NaN for fewer than two differences; when all are equal (std 0), 1 if
/// they are 0 and 0 otherwise (t is infinite).
double PairedTTestP(const std::vector<double>& differences);

/// The Wilcoxon signed-rank test's two-sided p of differences d_i, exact: zero differences
/// are dropped (Wilcoxon's method), tied |d_i| share their average rank, and W+ (the rank sum
/// of the positive d_i) is compared with its distribution over all 2^n sign patterns of
/// those ranks, computed by a dynamic programme over rank sums (exact with ties too, for
/// every n). p = min(1, 2 min(P(W+ <= w), P(W+ >= w))); 1 when no difference is non-zero.
double WilcoxonSignedRankP(const std::vector<double>& differences);

/// Both tests and the differences' statistics.
struct PairedTest {
  int n = 0;                // pairs
  double mean = 0.0;        // mean difference (0 for none)
  double std = 0.0;         // its sample std (0 for fewer than two)
  double t_p = 0.0;         // PairedTTestP (NaN for n < 2)
  double wilcoxon_p = 0.0;  // WilcoxonSignedRankP (NaN for n = 0)
};
/// @throws std::invalid_argument when a difference is not finite.
PairedTest ComparePaired(const std::vector<double>& differences);

}  // namespace srl::runtime
