#include "runtime/learn/dual.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "runtime/core/errors.h"
#include "runtime/learn/dual_ipopt.h"
#include "runtime/learn/dual_newton.h"
#include "runtime/learn/dual_subspace.h"

namespace srl::runtime::learn {

std::string ToString(const DualStatus& status) {
  std::string text = status.ipopt;
  switch (status.fallback) {
    case DualFallback::kNotUsed:
      break;
    case DualFallback::kConverged:
      text += "+newton_converged";
      break;
    case DualFallback::kStalled:
      text += "+newton_stalled";
      break;
    case DualFallback::kStopped:
      text += "+newton_stopped";
      break;
  }
  return status.kl_slack ? text + "+kl_slack" : text;
}

namespace {

double SampleStd(const Eigen::VectorXd& v) {
  if (v.size() < 2) return 0.0;
  return std::sqrt((v.array() - v.mean()).square().sum() / static_cast<double>(v.size() - 1));
}

void CheckFinite(const DualProblem& problem) {
  if (!(problem.epsilon > 0.0) || !std::isfinite(problem.epsilon) || !(problem.ridge >= 0.0)) {
    throw std::invalid_argument("learn.dual: epsilon = " + std::to_string(problem.epsilon) +
                                " and ridge = " + std::to_string(problem.ridge) +
                                ": need epsilon > 0 and ridge >= 0");
  }
  for (Eigen::Index i = 0; i < problem.rewards.size(); ++i) {
    if (!std::isfinite(problem.rewards[i])) {
      throw NumericalError("learn.dual", "non-finite reward at transition " + std::to_string(i));
    }
  }
  if (!problem.bellman.allFinite()) {
    throw NumericalError("learn.dual", "non-finite entry in the Bellman-error matrix");
  }
  if (problem.bellman.rows() != problem.rewards.size()) {
    throw std::invalid_argument("learn.dual: Bellman matrix has " +
                                std::to_string(problem.bellman.rows()) + " rows for " +
                                std::to_string(problem.rewards.size()) + " rewards");
  }
}

}  // namespace

Eigen::VectorXd SoftmaxWeights(const Eigen::VectorXd& delta, double eta) {
  const double top = delta.maxCoeff();
  Eigen::VectorXd u = ((delta.array() - top) / eta).exp().matrix();
  return u / u.sum();
}

double KlFromUniform(const Eigen::VectorXd& p) {
  const double n = static_cast<double>(p.size());
  double kl = 0.0;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    if (p[i] > 0.0) kl += p[i] * std::log(n * p[i]);
  }
  return kl;
}

DualEvaluation EvaluateDual(const DualProblem& problem, double eta, const Eigen::VectorXd& alpha,
                            bool with_hessian) {
  const Eigen::MatrixXd& d = problem.bellman;
  const double n = static_cast<double>(d.rows());
  const Eigen::VectorXd delta = problem.rewards + d * alpha;
  // Stable log-sum-exp: M = max delta, u = exp((delta - M)/eta), g = eta eps + M + eta log(U/n).
  const double top = delta.maxCoeff();
  const Eigen::ArrayXd u = ((delta.array() - top) / eta).exp();
  const double total = u.sum();
  DualEvaluation out;
  out.p = (u / total).matrix();
  out.value = eta * problem.epsilon + top + eta * std::log(total / n) +
              0.5 * problem.ridge * alpha.squaredNorm();
  out.kl = KlFromUniform(out.p);
  const Eigen::Index m = d.cols();
  out.gradient.resize(1 + m);
  out.gradient[0] =
      problem.epsilon + std::log(total / n) - out.p.dot((delta.array() - top).matrix()) / eta;
  out.gradient.tail(m).noalias() = d.transpose() * out.p;
  out.gradient.tail(m) += problem.ridge * alpha;
  if (!with_hessian) return out;
  // H = (1/eta) Cov_p(h), h_i = (-delta_i/eta, d_i): rows sqrt(p_i)(h_i - hbar), one product.
  Eigen::MatrixXd centred(d.rows(), 1 + m);
  const Eigen::VectorXd sqrt_p = out.p.array().sqrt().matrix();
  const double delta_bar = out.p.dot(delta);
  const Eigen::RowVectorXd d_bar = (d.transpose() * out.p).transpose();
  centred.col(0) = (-(delta.array() - delta_bar) / eta * sqrt_p.array()).matrix();
  centred.rightCols(m) = d;
  centred.rightCols(m).rowwise() -= d_bar;
  centred.rightCols(m).array().colwise() *= sqrt_p.array();
  out.hessian = Eigen::MatrixXd::Zero(1 + m, 1 + m);
  out.hessian.selfadjointView<Eigen::Lower>().rankUpdate(centred.transpose(), 1.0 / eta);
  out.hessian.diagonal().tail(m).array() += problem.ridge;
  out.hessian.triangularView<Eigen::StrictlyUpper>() = out.hessian.transpose();
  return out;
}

double SolveEtaForKl(const Eigen::VectorXd& delta, double epsilon, double eta_min, double eta_max) {
  auto kl_at = [&](double log_eta) {
    return KlFromUniform(SoftmaxWeights(delta, std::exp(log_eta)));
  };
  double lo = std::log(eta_min), hi = std::log(eta_max);
  if (kl_at(lo) <= epsilon) return eta_min;
  if (kl_at(hi) >= epsilon) return eta_max;
  for (int iteration = 0; iteration < 200 && hi - lo > 1e-12; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    (kl_at(mid) > epsilon ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

namespace {

// max_j |v_j| / std_j(D) over the columns of D with spread.
double MaxRelativeToSpread(const Eigen::MatrixXd& bellman, const Eigen::VectorXd& v) {
  const Eigen::RowVectorXd mean = bellman.colwise().mean();
  const double rows = static_cast<double>(std::max<Eigen::Index>(bellman.rows() - 1, 1));
  const Eigen::VectorXd std =
      ((bellman.rowwise() - mean).colwise().squaredNorm() / rows).array().sqrt().transpose();
  const double floor = 1e-12 * std::max(std.maxCoeff(), 1e-300);
  double worst = 0.0;
  for (Eigen::Index j = 0; j < v.size(); ++j) {
    if (std[j] > floor) worst = std::max(worst, std::abs(v[j]) / std[j]);
  }
  return worst;
}

}  // namespace

double MaxFeatureViolation(const Eigen::MatrixXd& bellman, const Eigen::VectorXd& p) {
  return MaxRelativeToSpread(bellman, bellman.transpose() * p);
}

double MaxStationarityViolation(const Eigen::MatrixXd& bellman, const Eigen::VectorXd& p,
                                double ridge, const Eigen::VectorXd& alpha) {
  return MaxRelativeToSpread(bellman, bellman.transpose() * p + ridge * alpha);
}

namespace {

struct Candidate {
  double eta = 0.0;  // on the scaled problem
  Eigen::VectorXd alpha;
};

// A point of the scaled problem in the problem's units, with the acceptance test's verdict.
struct Described {
  DualSolution solution;
  bool accepted = false;
};

// Fills everything but the solver fields from a point of the scaled problem.
Described Describe(const DualProblem& problem, const DualProblem& scaled, double scale,
                   double shift, const Candidate& point, double eta_min,
                   const DualSolverOptions& options) {
  Described described;
  DualSolution& out = described.solution;
  const DualEvaluation at = EvaluateDual(scaled, point.eta, point.alpha, false);
  out.eta = point.eta * scale;
  out.alpha = point.alpha * scale;
  out.p = at.p;
  out.weights = at.p * static_cast<double>(at.p.size());
  out.kl = at.kl;
  out.ess = 1.0 / at.p.squaredNorm();
  out.max_feature_violation = MaxFeatureViolation(problem.bellman, at.p);
  out.max_stationarity_violation =
      MaxStationarityViolation(problem.bellman, at.p, problem.ridge, out.alpha);
  out.dual_value = at.value * scale + shift;
  const bool kl_ok = std::abs(out.kl - problem.epsilon) <= options.kl_tolerance * problem.epsilon ||
                     (out.kl < problem.epsilon && point.eta <= eta_min * (1.0 + 1e-6));
  described.accepted = kl_ok && out.max_stationarity_violation <= options.feature_tolerance &&
                       std::isfinite(out.dual_value);
  out.status.kl_slack = out.kl < problem.epsilon && point.eta <= eta_min * (1.0 + 1e-6);
  return described;
}

}  // namespace

namespace {

// One solve of the scaled problem's (possibly restricted) form `reduced`: Ipopt, then the
// damped-Newton fall-back when Ipopt's point fails the acceptance test on the full problem.
// `lift` maps the reduced variables to the full alpha.
struct ReducedSolve {
  Described described;
  Eigen::VectorXd reduced_alpha;  // on the scaled problem
  double eta = 0.0;               // on the scaled problem
  std::string ipopt_status;
  int ipopt_iterations = 0;
  bool converged = false;
};

template <typename Lift>
ReducedSolve SolveReduced(const DualProblem& problem, const DualProblem& scaled,
                          const DualProblem& reduced, double scale, double shift, double eta_start,
                          const Eigen::VectorXd& alpha_start, double eta_min, double eta_max,
                          const DualSolverOptions& options, Lift lift) {
  const internal::IpoptDualOutcome run =
      internal::RunIpoptDual(reduced, eta_start, alpha_start, eta_min, eta_max, options);
  ReducedSolve out;
  out.described = Describe(problem, scaled, scale, shift, {run.eta, lift(run.alpha)}, eta_min,
                           options);
  out.described.solution.status.ipopt = run.status;
  out.described.solution.solver_iterations = run.iterations;
  out.reduced_alpha = run.alpha;
  out.eta = run.eta;
  out.ipopt_status = run.status;
  out.ipopt_iterations = run.iterations;
  out.converged = run.converged;
  if (out.described.accepted || options.fallback_iterations <= 0) return out;
  const bool ipopt_point_usable =
      std::isfinite(out.described.solution.dual_value) && run.alpha.allFinite();
  const internal::NewtonDualOutcome newton = internal::RunDampedNewtonDual(
      reduced, ipopt_point_usable ? run.eta : eta_start,
      ipopt_point_usable ? run.alpha : alpha_start, eta_min, eta_max, options.tolerance,
      options.fallback_iterations);
  Described fallback = Describe(problem, scaled, scale, shift, {newton.eta, lift(newton.alpha)},
                                eta_min, options);
  if (std::isfinite(out.described.solution.dual_value) &&
      !(fallback.solution.dual_value <= out.described.solution.dual_value)) {
    return out;
  }
  fallback.solution.status.ipopt = run.status;
  fallback.solution.status.fallback = newton.converged ? DualFallback::kConverged
                                      : newton.stalled ? DualFallback::kStalled
                                                       : DualFallback::kStopped;
  fallback.solution.solver_iterations = run.iterations + newton.iterations;
  out.described = std::move(fallback);
  out.reduced_alpha = newton.alpha;
  out.eta = newton.eta;
  out.converged = newton.converged;
  return out;
}

}  // namespace

DualSolution SolveDual(const DualProblem& problem, const DualSolverOptions& options) {
  CheckFinite(problem);
  // Work on (r - mean)/s: p is unchanged, g = s g_scaled + mean, eta = s eta_scaled,
  // alpha = s alpha_scaled, and the ridge becomes rho s so that the minimiser is the same.
  const double shift = problem.rewards.mean();
  double scale = SampleStd(problem.rewards);
  if (!(scale > 1e-300)) scale = 1.0;
  DualProblem scaled = problem;
  scaled.rewards = (problem.rewards.array() - shift).matrix() / scale;
  scaled.ridge = problem.ridge * scale;
  const double eta_max = options.eta_max / scale;
  const Eigen::Index m = problem.bellman.cols();
  const bool subspace = options.subspace_tolerance > 0.0 && scaled.ridge > 0.0 && m > 1;
  internal::RowSpaceBasis basis;
  if (subspace) {
    basis = internal::ComputeRowSpaceBasis(scaled.bellman, options.subspace_tolerance,
                                           options.subspace_width,
                                           options.subspace_power_iterations);
  }
  double effective_rank = 0.0;
  if (subspace && basis.singular_values.size() > 0) {
    const Eigen::ArrayXd power = basis.singular_values.array().square();
    const Eigen::ArrayXd share = power / power.sum();
    double entropy = 0.0;
    for (double q : share) entropy -= q > 0.0 ? q * std::log(q) : 0.0;
    effective_rank = std::exp(entropy);
  }
  struct Attempt {
    ReducedSolve solve;
    int rank = 0;
    double gap_bound = 0.0;
    double start = 0.0;
  };
  // The start: alpha at the dual's large-eta end, where g -> mean(delta) + var(delta) / (2 eta)
  // is minimised by the ridge least-squares fit of the Bellman errors to the rewards, and eta
  // from the KL bound at that alpha. Near convergence (eta small against the reward spread) g
  // is close to a max over samples, and Newton steps from alpha = 0 are cut short for tens of
  // iterations; from this start the solve takes 19 (docs/learner.md, "The dual's start").
  auto least_squares_start = [&](const Eigen::MatrixXd& d) {
    Eigen::MatrixXd gram = d.transpose() * d;
    gram.diagonal().array() += scaled.ridge;
    const Eigen::LLT<Eigen::MatrixXd> llt(gram);
    const Eigen::VectorXd alpha = -llt.solve(d.transpose() * scaled.rewards);
    return llt.info() == Eigen::Success && alpha.allFinite()
               ? alpha
               : Eigen::VectorXd(Eigen::VectorXd::Zero(d.cols()));
  };
  auto solve_with = [&](double eta_min) {
    Attempt a;
    a.rank = static_cast<int>(m);
    if (!subspace) {
      const Eigen::VectorXd alpha_start = least_squares_start(scaled.bellman);
      a.start = SolveEtaForKl(scaled.rewards + scaled.bellman * alpha_start, problem.epsilon,
                              eta_min, eta_max);
      a.solve = SolveReduced(problem, scaled, scaled, scale, shift, a.start, alpha_start, eta_min,
                             eta_max, options, [](const Eigen::VectorXd& alpha) { return alpha; });
      return a;
    }
    Eigen::VectorXd beta_start = least_squares_start(basis.dv);
    a.start = SolveEtaForKl(scaled.rewards + basis.dv * beta_start, problem.epsilon, eta_min,
                            eta_max);
    double eta_start = a.start;
    int ipopt_iterations = 0;
    for (int extension = 0;; ++extension) {
      DualProblem reduced;
      reduced.bellman = basis.dv;
      reduced.rewards = scaled.rewards;
      reduced.epsilon = scaled.epsilon;
      reduced.ridge = scaled.ridge;
      a.solve = SolveReduced(
          problem, scaled, reduced, scale, shift, eta_start, beta_start, eta_min, eta_max, options,
          [&](const Eigen::VectorXd& beta) { return Eigen::VectorXd(basis.v * beta); });
      ipopt_iterations += a.solve.described.solution.solver_iterations;
      // g_restricted - g* <= ||grad_alpha g||^2 / (2 rho), the gradient taken in all of R^m.
      const Eigen::VectorXd alpha = basis.v * a.solve.reduced_alpha;
      const DualEvaluation at = EvaluateDual(scaled, a.solve.eta, alpha, false);
      const Eigen::VectorXd grad = at.gradient.tail(m);
      a.gap_bound = grad.squaredNorm() / (2.0 * scaled.ridge);
      a.rank = static_cast<int>(basis.v.cols());
      if (a.gap_bound <= options.subspace_gap_tolerance * (1.0 + std::abs(at.value)) ||
          extension >= options.subspace_extensions || !std::isfinite(a.gap_bound) ||
          !internal::ExtendRowSpaceBasis(scaled.bellman, grad, basis)) {
        break;
      }
      eta_start = a.solve.eta;
      beta_start.resize(basis.v.cols());
      beta_start << a.solve.reduced_alpha, 0.0;
    }
    a.solve.described.solution.solver_iterations = ipopt_iterations;
    return a;
  };
  double eta_min = std::max(options.eta_min / scale, options.eta_min_relative);
  Attempt attempt = solve_with(eta_min);
  // A slack KL bound puts the optimum at eta's lower bound, where g sharpens towards a max as
  // the bound falls. Where the solve could not reach stationarity there, the bound rises
  // tenfold (at most to eta_min_relative_max std(r)) until it can: each such answer is a
  // valid step, with KL below epsilon.
  while (!attempt.solve.described.accepted && attempt.solve.described.solution.status.kl_slack &&
         10.0 * eta_min <= options.eta_min_relative_max * (1.0 + 1e-9)) {
    eta_min *= 10.0;
    attempt = solve_with(eta_min);
  }
  ReducedSolve& solve = attempt.solve;
  const double start = attempt.start;
  const int rank = attempt.rank;
  const double gap_bound = attempt.gap_bound;
  DualSolution out = std::move(solve.described.solution);
  out.start_eta = start * scale;
  out.subspace_rank = rank;
  out.subspace_gap_bound = gap_bound * scale;
  out.bellman_effective_rank = effective_rank;
  if (!solve.described.accepted) {
    std::ostringstream message;
    message << "Ipopt returned " << solve.ipopt_status << " after " << solve.ipopt_iterations
            << " iterations";
    if (out.status.fallback != DualFallback::kNotUsed) {
      message << ", the damped-Newton fall-back "
              << (solve.converged ? "converged" : "did not converge") << " ("
              << ToString(out.status) << ", " << out.solver_iterations << " iterations in all)";
    }
    message << ", and the solution fails the acceptance test (KL = "
            << out.kl << " for epsilon = " << problem.epsilon << ", eta = " << out.eta
            << (solve.eta <= eta_min * (1.0 + 1e-6) ? " at its lower bound" : "")
            << ", max stationarity violation = " << out.max_stationarity_violation << ")";
    throw NumericalError("learn.dual", message.str());
  }
  return out;
}

}  // namespace srl::runtime::learn
