#include "runtime/learn/quasi_newton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace srl::runtime::learn {
namespace {

// Backtracking shrinks the step by a factor in [kShrinkMin, kShrinkMax] (the minimiser of the
// quadratic through f(x), the slope and the rejected trial, safeguarded), and by kShrinkFailed
// after a non-finite trial, which carries no curvature information.
constexpr double kShrinkMin = 0.1;
constexpr double kShrinkMax = 0.5;
constexpr double kShrinkFailed = 0.25;
// A curvature pair (s, y) updates the inverse Hessian only if s^T y > kCurvature |s| |y|:
// otherwise the update would lose positive definiteness or be dominated by rounding.
constexpr double kCurvature = 1e-10;

bool AtLowerPushedOut(double x, double lower, double g) { return x <= lower && g > 0.0; }
bool AtUpperPushedOut(double x, double upper, double g) { return x >= upper && g < 0.0; }

// The gradient with the components that push against an active bound set to 0: what is left
// is zero exactly at a point satisfying the box's first-order (KKT) conditions.
Eigen::VectorXd ProjectedGradient(const Eigen::VectorXd& x, const Eigen::VectorXd& g,
                                  const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  Eigen::VectorXd pg = g;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (AtLowerPushedOut(x[i], lower[i], g[i]) || AtUpperPushedOut(x[i], upper[i], g[i])) {
      pg[i] = 0.0;
    }
  }
  return pg;
}

// The quasi-Newton direction on the free coordinates, -H_FF g_F, zero on the others. A
// coordinate is fixed if it sits on a bound and either the gradient or the direction points
// out of the box; fixing one changes the others' direction, so this repeats until no
// direction leaves the box. Then for small steps the path x + alpha d stays in the box and
// g^T d = -g_F^T H_FF g_F < 0 (H positive definite), so backtracking ends.
Eigen::VectorXd Direction(const Eigen::MatrixXd& h, const Eigen::VectorXd& x,
                          const Eigen::VectorXd& g, const Eigen::VectorXd& lower,
                          const Eigen::VectorXd& upper) {
  const Eigen::Index n = x.size();
  std::vector<bool> free(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    free[i] = !AtLowerPushedOut(x[i], lower[i], g[i]) && !AtUpperPushedOut(x[i], upper[i], g[i]);
  }
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  for (Eigen::Index round = 0; round <= n; ++round) {
    d.setZero();
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!free[i]) continue;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (free[j]) d[i] -= h(i, j) * g[j];
      }
    }
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (free[i] && ((x[i] <= lower[i] && d[i] < 0.0) || (x[i] >= upper[i] && d[i] > 0.0))) {
        free[i] = false;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return d;
}

}  // namespace

QuasiNewtonResult MinimiseQuasiNewton(const ValueAndGradientFunction& f,
                                      const Eigen::VectorXd& start, const Eigen::VectorXd& lower,
                                      const Eigen::VectorXd& upper,
                                      const QuasiNewtonOptions& options) {
  const Eigen::Index n = start.size();
  QuasiNewtonResult result;
  auto evaluate = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    ++result.evaluations;
    g->resize(n);
    const double v = f(x, g);
    return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
  };
  auto project = [&](const Eigen::VectorXd& x) { return x.cwiseMax(lower).cwiseMin(upper); };

  Eigen::VectorXd x = project(start), g;
  double value = evaluate(x, &g);
  result.point = x;
  result.value = value;
  if (!std::isfinite(value)) {
    result.projected_gradient = std::numeric_limits<double>::infinity();
    result.stop = QuasiNewtonStop::kNonFiniteStart;
    return result;
  }
  // Inverse-Hessian approximation; until the first curvature pair, steps are steepest descent
  // of max-norm initial_step.
  Eigen::MatrixXd h = Eigen::MatrixXd::Identity(n, n);
  bool have_curvature = false;
  auto finish = [&](QuasiNewtonStop stop) {
    result.point = x;
    result.value = value;
    result.projected_gradient = ProjectedGradient(x, g, lower, upper).lpNorm<Eigen::Infinity>();
    result.stop = stop;
    return result;
  };

  while (true) {
    const Eigen::VectorXd pg = ProjectedGradient(x, g, lower, upper);
    const double scale = std::max(1.0, std::abs(value));
    if (pg.lpNorm<Eigen::Infinity>() <= options.gradient_tolerance * scale) {
      return finish(QuasiNewtonStop::kGradient);
    }
    if (result.evaluations >= options.max_evaluations) return finish(QuasiNewtonStop::kEvaluations);

    Eigen::VectorXd d = have_curvature ? Direction(h, x, g, lower, upper) : Eigen::VectorXd();
    if (!have_curvature || g.dot(d) >= 0.0) {
      h.setIdentity();
      have_curvature = false;
      d = Direction(h, x, g, lower, upper);
      const double length = d.lpNorm<Eigen::Infinity>();
      if (length > 0.0) d *= options.initial_step / length;
    }
    const double slope = g.dot(d);  // phi'(0) of phi(alpha) = f(x + alpha d)

    // Backtracking along the projected path P(x + alpha d), Armijo on the actual step.
    double alpha = 1.0, trial_value = 0.0;
    Eigen::VectorXd trial, trial_gradient;
    bool accepted = false;
    while (result.evaluations < options.max_evaluations) {
      trial = project(x + alpha * d);
      const Eigen::VectorXd step = trial - x;
      // Steps below rounding of x: no further decrease is representable along d.
      if (step.lpNorm<Eigen::Infinity>() <=
          std::numeric_limits<double>::epsilon() * (1.0 + x.lpNorm<Eigen::Infinity>())) {
        break;
      }
      trial_value = evaluate(trial, &trial_gradient);
      if (trial_value <= value + options.armijo * g.dot(step)) {
        accepted = true;
        break;
      }
      if (std::isfinite(trial_value)) {
        const double curvature = trial_value - value - slope * alpha;
        const double minimiser =
            curvature > 0.0 ? -slope * alpha * alpha / (2.0 * curvature) : kShrinkMax * alpha;
        alpha = std::clamp(minimiser, kShrinkMin * alpha, kShrinkMax * alpha);
      } else {
        alpha *= kShrinkFailed;
      }
    }
    if (!accepted) {
      if (result.evaluations >= options.max_evaluations) {
        return finish(QuasiNewtonStop::kEvaluations);
      }
      // A stale curvature model can point nowhere useful; retry once along steepest descent.
      if (have_curvature) {
        have_curvature = false;
        continue;
      }
      return finish(QuasiNewtonStop::kLineSearch);
    }

    // BFGS update of the inverse Hessian (Nocedal & Wright eq. 6.17), the first pair also
    // setting its scale (eq. 6.20).
    const Eigen::VectorXd s = trial - x, y = trial_gradient - g;
    const double sy = s.dot(y);
    if (sy > kCurvature * s.norm() * y.norm()) {
      if (!have_curvature) {
        h = Eigen::MatrixXd::Identity(n, n) * (sy / y.squaredNorm());
        have_curvature = true;
      }
      const double rho = 1.0 / sy;
      const Eigen::VectorXd hy = h * y;
      // (I - rho s y^T) H (I - rho y s^T) + rho s s^T, expanded.
      h += (rho * rho * y.dot(hy) + rho) * (s * s.transpose()) -
           rho * (hy * s.transpose() + s * hy.transpose());
    }
    const double decrease = value - trial_value;
    x = trial;
    value = trial_value;
    g = trial_gradient;
    ++result.iterations;
    if (decrease <= options.value_tolerance * std::max(1.0, std::abs(value))) {
      return finish(QuasiNewtonStop::kValueChange);
    }
  }
}

}  // namespace srl::runtime::learn
