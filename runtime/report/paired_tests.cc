#include "runtime/report/paired_tests.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "runtime/report/table_text.h"

namespace srl::runtime {
namespace {

// The continued fraction of I_x(a, b) by the modified Lentz method; converges quickly for
// x < (a + 1) / (a + b + 2), where it is used.
double BetaContinuedFraction(double a, double b, double x) {
  constexpr int kMaxTerms = 10000;
  constexpr double kEpsilon = 1e-16, kTiny = 1e-300;
  const auto guard = [&](double v) { return std::abs(v) < kTiny ? kTiny : v; };
  double c = 1.0, d = 1.0 / guard(1.0 - (a + b) * x / (a + 1.0));
  double h = d;
  for (int m = 1; m <= kMaxTerms; ++m) {
    const double m2 = 2.0 * m;
    const double even = m * (b - m) * x / ((a - 1.0 + m2) * (a + m2));
    d = 1.0 / guard(1.0 + even * d);
    c = guard(1.0 + even / c);
    h *= d * c;
    const double odd = -(a + m) * (a + b + m) * x / ((a + m2) * (a + 1.0 + m2));
    d = 1.0 / guard(1.0 + odd * d);
    c = guard(1.0 + odd / c);
    h *= d * c;
    if (std::abs(d * c - 1.0) < kEpsilon) break;
  }
  return h;
}

}  // namespace

double RegularizedIncompleteBeta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0 && x <= 1.0)) {
    throw std::invalid_argument("incomplete beta: needs a, b > 0 and x in [0, 1]");
  }
  if (x == 0.0 || x == 1.0) return x;
  // x^a (1 - x)^b / (a B(a, b)) times the continued fraction; the symmetry
  // I_x(a, b) = 1 - I_{1-x}(b, a) keeps the fraction in its fast range.
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

double StudentTwoSidedP(double t, double dof) {
  if (!(dof > 0.0) || std::isnan(t)) {
    throw std::invalid_argument("Student t: needs dof > 0 and a number t");
  }
  if (std::isinf(t)) return 0.0;
  return RegularizedIncompleteBeta(dof / 2.0, 0.5, dof / (dof + t * t));
}

double PairedTTestP(const std::vector<double>& differences) {
  const size_t n = differences.size();
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  double mean = 0.0, std = 0.0;
  MeanStd(differences, mean, std);
  if (std == 0.0) return mean == 0.0 ? 1.0 : 0.0;
  const double t = mean / (std / std::sqrt(static_cast<double>(n)));
  return StudentTwoSidedP(t, static_cast<double>(n - 1));
}

double WilcoxonSignedRankP(const std::vector<double>& differences) {
  std::vector<std::pair<double, bool>> magnitudes;  // |d|, d > 0
  for (double d : differences) {
    if (d != 0.0) magnitudes.push_back({std::abs(d), d > 0.0});
  }
  if (magnitudes.empty()) return 1.0;
  std::sort(magnitudes.begin(), magnitudes.end());
  const size_t n = magnitudes.size();
  // Ranks doubled, so that average ranks of ties are integers: positions i..j-1 (from 0)
  // share rank (i + 1 + j) / 2.
  std::vector<size_t> doubled(n);
  size_t observed = 0;  // 2 W+
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j < n && magnitudes[j].first == magnitudes[i].first) ++j;
    for (size_t k = i; k < j; ++k) {
      doubled[k] = i + 1 + j;
      if (magnitudes[k].second) observed += doubled[k];
    }
    i = j;
  }
  // P(2 W+ = s) under the null: each rank's sign is + or - with probability 1/2.
  std::vector<double> probability(n * (n + 1) + 1, 0.0);
  probability[0] = 1.0;
  size_t reach = 0;  // the largest sum so far
  for (size_t rank : doubled) {
    reach += rank;
    // Downwards, so that probability[s - rank] is still the value before this rank.
    for (size_t s = reach; s >= rank; --s) {
      probability[s] = 0.5 * (probability[s] + probability[s - rank]);
    }
    for (size_t s = 0; s < rank; ++s) probability[s] *= 0.5;
  }
  double lower = 0.0, upper = 0.0;
  for (size_t s = 0; s <= reach; ++s) {
    if (s <= observed) lower += probability[s];
    if (s >= observed) upper += probability[s];
  }
  return std::min(1.0, 2.0 * std::min(lower, upper));
}

PairedTest ComparePaired(const std::vector<double>& differences) {
  for (double d : differences) {
    if (!std::isfinite(d)) throw std::invalid_argument("paired tests: a difference is not finite");
  }
  PairedTest test;
  test.n = static_cast<int>(differences.size());
  MeanStd(differences, test.mean, test.std);
  test.t_p = PairedTTestP(differences);
  test.wilcoxon_p = differences.empty() ? std::numeric_limits<double>::quiet_NaN()
                                        : WilcoxonSignedRankP(differences);
  return test;
}

}  // namespace srl::runtime
