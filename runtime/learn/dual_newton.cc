#include "runtime/learn/dual_newton.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <vector>

namespace srl::runtime::learn::internal {
namespace {

// mu is kept within [kMuFloor, kMuCeiling] times the mean Hessian diagonal.
constexpr double kMuFloor = 1e-12;
constexpr double kMuCeiling = 1e12;
// A step is taken when the actual decrease is at least this fraction of the predicted one.
constexpr double kAcceptRatio = 1e-4;
constexpr int kMaxRejectionsPerStep = 40;
// Stalled: over this many steps g fell by less than kStallDecrease (1 + |g|). This happens
// when eta sits at its lower bound and the dual degenerates to a max over samples
// (docs/learner.md): the Hessian grows like 1 / eta and the steps vanish.
constexpr int kStallSteps = 10;
constexpr double kStallDecrease = 1e-10;

}  // namespace

NewtonDualOutcome RunDampedNewtonDual(const DualProblem& problem, double eta,
                                      Eigen::VectorXd alpha, double eta_min, double eta_max,
                                      double tolerance, int max_iterations) {
  NewtonDualOutcome out;
  const Eigen::Index dim = 1 + alpha.size();
  Eigen::VectorXd x(dim);
  x << std::clamp(eta, eta_min, eta_max), alpha;
  DualEvaluation at = EvaluateDual(problem, x[0], x.tail(dim - 1), true);
  double mu = -1.0;  // relative to the mean Hessian diagonal, set at the first step
  std::vector<double> values = {at.value};
  while (out.iterations < max_iterations) {
    if (at.gradient.lpNorm<Eigen::Infinity>() <= tolerance) {
      out.converged = true;
      break;
    }
    const double scale = std::max(at.hessian.diagonal().mean(), 1e-300);
    if (mu < 0.0) mu = 1e-6;
    bool stepped = false;
    for (int rejection = 0; rejection < kMaxRejectionsPerStep && !stepped; ++rejection) {
      Eigen::MatrixXd damped = at.hessian;
      damped.diagonal().array() += mu * scale;
      const Eigen::LLT<Eigen::MatrixXd> llt(damped);
      if (llt.info() != Eigen::Success) {
        mu = std::min(mu * 10.0, kMuCeiling);
        continue;
      }
      Eigen::VectorXd step = llt.solve(-at.gradient);
      // Keep eta positive: at most a tenfold decrease per step.
      if (x[0] + step[0] < 0.1 * x[0]) step *= 0.9 * x[0] / -step[0];
      Eigen::VectorXd trial = x + step;
      trial[0] = std::clamp(trial[0], eta_min, eta_max);
      step = trial - x;
      const double predicted =
          -(at.gradient.dot(step) + 0.5 * step.dot(at.hessian * step));
      const DualEvaluation next = EvaluateDual(problem, trial[0], trial.tail(dim - 1), false);
      const double actual = at.value - next.value;
      if (std::isfinite(next.value) && predicted > 0.0 && actual >= kAcceptRatio * predicted) {
        x = trial;
        at = EvaluateDual(problem, x[0], x.tail(dim - 1), true);
        mu = std::max(mu * (actual > 0.75 * predicted ? 0.1 : 0.5), kMuFloor);
        stepped = true;
      } else {
        mu = std::min(mu * 10.0, kMuCeiling);
      }
    }
    if (!stepped) break;  // no decrease even with the heaviest damping: at the optimum
    ++out.iterations;
    values.push_back(at.value);
    if (values.size() > kStallSteps &&
        values[values.size() - 1 - kStallSteps] - at.value <
            kStallDecrease * (1.0 + std::abs(at.value))) {
      out.stalled = true;
      break;
    }
  }
  if (!out.converged) out.converged = at.gradient.lpNorm<Eigen::Infinity>() <= tolerance;
  out.eta = x[0];
  out.alpha = x.tail(dim - 1);
  return out;
}

}  // namespace srl::runtime::learn::internal
