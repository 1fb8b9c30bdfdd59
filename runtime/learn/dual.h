// The NP-REPS dual g(eta, alpha) (docs/algorithms.md 2.7-2.11): stable evaluation with its exact
// gradient and Hessian, and its solution by Ipopt with an acceptance test on the result.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>

#include "runtime/core/enum_names.h"

namespace srl::runtime::learn {

/// The dual's data: Bellman-error matrix D (n x m), rewards r (n), KL bound and alpha ridge.
/// g(eta, alpha) = eta eps + eta log((1/n) sum_i exp(delta_i/eta)) + (rho/2)||alpha||^2,
/// delta = r + D alpha. epsilon has no default here: it is the learner's (NpRepsConfig), and a
/// problem without one is rejected.
struct DualProblem {
  Eigen::MatrixXd bellman;
  Eigen::VectorXd rewards;
  double epsilon = std::numeric_limits<double>::quiet_NaN();
  double ridge = 0.0;
};

/// Value and derivatives at one point. Derivatives are ordered (eta, alpha_1..alpha_m).
struct DualEvaluation {
  double value = 0.0;
  Eigen::VectorXd gradient;
  /// Full symmetric (1+m) x (1+m) matrix; empty unless requested.
  Eigen::MatrixXd hessian;
  /// Softmax weights p_i of delta/eta (sum 1).
  Eigen::VectorXd p;
  /// KL(p || uniform) = sum_i p_i log(n p_i).
  double kl = 0.0;
};

/// g, its gradient (docs/algorithms.md 2.8) and optionally its Hessian (1/eta) Cov_p(h) + rho.
/// The Hessian costs one n x (1+m) x (1+m) matrix product.
DualEvaluation EvaluateDual(const DualProblem& problem, double eta, const Eigen::VectorXd& alpha,
                            bool with_hessian);

/// Softmax p_i = exp(delta_i/eta) / sum_j exp(delta_j/eta), evaluated stably.
Eigen::VectorXd SoftmaxWeights(const Eigen::VectorXd& delta, double eta);
/// sum_i p_i log(n p_i), with 0 log 0 = 0.
double KlFromUniform(const Eigen::VectorXd& p);

/// The eta with KL(p(eta)) = epsilon for fixed delta, by bisection on log eta within
/// [eta_min, eta_max] (KL decreases monotonically in eta). Returns eta_min when even there
/// KL < epsilon (e.g. equal deltas), eta_max when KL > epsilon at eta_max.
double SolveEtaForKl(const Eigen::VectorXd& delta, double epsilon, double eta_min, double eta_max);

enum class HessianMode {
  kExact,          ///< value, gradient and the exact dense Hessian
  kLimitedMemory,  ///< Ipopt's L-BFGS: value and gradient only
};
constexpr std::array<Spelling<HessianMode>, 2> Spellings(HessianMode) {
  return {{{HessianMode::kExact, "exact"}, {HessianMode::kLimitedMemory, "limited_memory"}}};
}

struct DualSolverOptions {
  HessianMode hessian = HessianMode::kExact;
  /// eta's bounds in reward units; the lower one is also at least eta_min_relative std(r).
  /// When the KL bound is slack (KL < epsilon however small eta is, as when D has full row
  /// rank and the values can absorb the rewards), the optimum is at the lower bound, and there
  /// g is a log-sum-exp at temperature eta: a bound relative to the reward spread keeps that
  /// problem smooth, so it is solved to stationarity like any other (docs/learner.md).
  double eta_min = 1e-8;
  double eta_max = 1e8;
  double eta_min_relative = 1e-4;
  /// When the KL bound is slack and the solve at the lower bound does not reach stationarity,
  /// the lower bound rises tenfold at a time up to eta_min_relative_max std(r).
  double eta_min_relative_max = 1e-1;
  /// Ipopt's max_iter and tol (on the reward-scaled problem). Well-posed pendulum duals take
  /// 10-45 iterations; the bound stops Ipopt's line search from creeping along the
  /// near-unbounded directions of a small ridge (docs/learner.md).
  int max_iterations = 50;
  double tolerance = 1e-9;
  /// Ipopt's first variable is log eta (true) or eta.
  bool log_eta = true;
  /// Subspace solve: alpha = V beta for the right singular vectors of D with singular value
  /// above subspace_tolerance * s_1 (0: solve in all m variables). The restriction's excess
  /// over the full dual's minimum is at most ||D^T p + rho alpha||^2 / (2 rho) (rho-strong
  /// convexity in alpha); while that bound exceeds subspace_gap_tolerance (1 + |g|) on the
  /// reward-scaled problem the basis gains that gradient's direction and the solve resumes
  /// from its last point, at most subspace_extensions times.
  double subspace_tolerance = 1e-4;
  int subspace_width = 384;
  int subspace_power_iterations = 0;
  double subspace_gap_tolerance = 1e-9;
  int subspace_extensions = 20;
  /// Steps of the damped-Newton fall-back, run from Ipopt's last point when Ipopt's result
  /// fails the acceptance test.
  int fallback_iterations = 200;
  /// Acceptance test: |KL - eps| <= kl_tolerance * eps (or KL < eps with eta at its lower
  /// bound) and stationarity max_j |(D^T p + rho alpha)_j| / std_j(D) <= feature_tolerance.
  double kl_tolerance = 0.1;
  double feature_tolerance = 1e-3;
};

/// The damped-Newton fall-back, when its result was taken (docs/learner.md).
enum class DualFallback {
  kNotUsed,    ///< Ipopt's result was kept
  kConverged,  ///< the gradient's max norm reached the tolerance
  kStalled,    ///< g no longer decreased
  kStopped,    ///< the step limit
};

/// How a dual was solved.
struct DualStatus {
  /// Ipopt's return status by name, e.g. "Solve_Succeeded".
  std::string ipopt;
  DualFallback fallback = DualFallback::kNotUsed;
  /// eta at its lower bound with KL < epsilon: the KL bound does not bind (a valid optimum).
  bool kl_slack = false;
};
/// The status as curve.csv's solver_status records it: Ipopt's status, then
/// "+newton_converged", "+newton_stalled" or "+newton_stopped" when the fall-back's result was
/// taken, then "+kl_slack", e.g. "Maximum_Iterations_Exceeded+newton_converged".
std::string ToString(const DualStatus& status);

/// The solved dual in the problem's own (unscaled) reward units; it passed the acceptance
/// test (SolveDual throws for one that does not).
struct DualSolution {
  double eta = 0.0;
  Eigen::VectorXd alpha;
  Eigen::VectorXd p;
  /// w = n p (mean 1): the importance weights for the policy fit.
  Eigen::VectorXd weights;
  double kl = 0.0;
  /// 1 / sum p^2.
  double ess = 0.0;
  /// max_j |(D^T p)_j| / std_j(D): how far the reweighted samples are from matching the
  /// features; at the optimum it is rho |alpha_j| / std_j(D), not 0, because of the ridge.
  double max_feature_violation = 0.0;
  /// max_j |(D^T p + rho alpha)_j| / std_j(D): the alpha gradient, 0 at the optimum.
  double max_stationarity_violation = 0.0;
  double dual_value = 0.0;
  DualStatus status;
  /// Ipopt's iterations plus the fall-back's steps.
  int solver_iterations = 0;
  /// Start point: eta from the KL bisection at the least-squares alpha (the ridge fit of the
  /// Bellman errors to the rewards, g's minimiser as eta grows large).
  double start_eta = 0.0;
  /// Dimension of alpha's subspace (m when solved in all variables) and the bound on how far
  /// the restricted minimum can lie above the full one, in reward units.
  int subspace_rank = 0;
  double subspace_gap_bound = 0.0;
  /// exp of the entropy of D's normalised squared singular values s_k^2 / sum s^2 over the
  /// captured spectrum (0 when solved in all variables): how many directions carry D.
  double bellman_effective_rank = 0.0;
};

/// max_j |(D^T p)_j| / std_j(D), std over the rows of D (columns of zero spread are skipped).
double MaxFeatureViolation(const Eigen::MatrixXd& bellman, const Eigen::VectorXd& p);
/// max_j |(D^T p + ridge alpha)_j| / std_j(D), skipping the same columns.
double MaxStationarityViolation(const Eigen::MatrixXd& bellman, const Eigen::VectorXd& p,
                                double ridge, const Eigen::VectorXd& alpha);

/// Solves min g over eta in [eta_min, eta_max], alpha free, by Ipopt on the problem with
/// rewards divided by their standard deviation (eta and alpha multiplied back), starting from
/// alpha = 0 and the KL bisection for eta. Ipopt solves run one at a time (it is not
/// thread-safe); callers must not solve concurrently.
/// The acceptance test is applied whatever Ipopt's status; when Ipopt's result fails it, the
/// damped-Newton fall-back continues from Ipopt's last point and the better of the two is
/// kept. A result that still fails the test is a failed dual: it reaches the caller only as
/// the exception, never as a returned solution.
/// @throws NumericalError("learn.dual") on non-finite rewards or D, or when the result fails
/// the acceptance test (the message names Ipopt's status, the fall-back's and the test).
DualSolution SolveDual(const DualProblem& problem, const DualSolverOptions& options = {});

}  // namespace srl::runtime::learn
