// The generalising policy of NP-REPS (docs/algorithms.md 4): a Gaussian policy linear in random
// Fourier features, fitted by importance-weighted (tempered) Bayesian linear regression, and
// the wide state-independent initial policy.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "runtime/core/component.h"
#include "runtime/core/random.h"
#include "runtime/learn/censored_regression.h"

#include "runtime/core/enum_names.h"

namespace srl::runtime::learn {

struct Rollouts;

/// phi(x) = sqrt(2/F) cos(omega_k^T x + b_k), omega_k = z_k / l (element-wise), with
/// z_k ~ N(0, I) and b_k ~ U[0, 2 pi) drawn once from a seed, so changing l is deterministic.
class RandomFourierFeatures {
 public:
  RandomFourierFeatures(int input_size, int feature_count, uint64_t seed);

  int input_size() const { return static_cast<int>(z_.rows()); }
  int feature_count() const { return static_cast<int>(z_.cols()); }
  /// Phi (n x F) for rows of `x` and per-dimension bandwidths `lengths`.
  Eigen::MatrixXd Map(const Eigen::MatrixXd& x, const Eigen::VectorXd& lengths) const;
  /// (x ./ lengths) Z: with a shared multiplier s, Map(x, s lengths) = FromProjection(P, 1/s).
  Eigen::MatrixXd Project(const Eigen::MatrixXd& x, const Eigen::VectorXd& lengths) const;
  Eigen::MatrixXd FromProjection(const Eigen::MatrixXd& projection, double inverse_scale) const;

 private:
  Eigen::MatrixXd z_;     // d x F
  Eigen::RowVectorXd b_;  // F
};

/// Posterior of the tempered regression, shared by all action dimensions:
/// A = Phi^T W Phi / sn^2 + I / sp^2, mean = A^{-1} Phi^T W a / sn^2, covariance = A^{-1}.
struct BayesianLinearFit {
  Eigen::MatrixXd mean;        // F x k
  Eigen::MatrixXd covariance;  // F x F
  double prior_std = 1.0;
  double noise_std = 1.0;
  /// The regression targets t: the actions, with the censored ones completed (E-step at the fitted mean).
  Eigen::MatrixXd targets;
  /// Newton iterations of the censored fit (0 without censoring).
  int censored_iterations = 0;
};

struct RffPolicyOptions;

/// With `censored` (policy_target = censored, docs/algorithms.md 4.5), `actions` are the
/// executed actions and those at the limit enter through their tail mass: the mean is the MAP
/// of the censored (Tobit) regression at these sigma_p, sigma_n (CensoredRegressionMap, with
/// options.censored_iterations and censored_tolerance), and the covariance stays A^{-1}.
/// @throws NumericalError("learn.policy") if A is not positive definite.
BayesianLinearFit FitTemperedRegression(const Eigen::MatrixXd& phi, const Eigen::MatrixXd& actions,
                                        const Eigen::VectorXd& weights, double prior_std,
                                        double noise_std, const CensoredSides* censored,
                                        const Eigen::VectorXd& action_limit,
                                        const RffPolicyOptions& options);
/// The uncensored fit.
BayesianLinearFit FitTemperedRegression(const Eigen::MatrixXd& phi, const Eigen::MatrixXd& actions,
                                        const Eigen::VectorXd& weights, double prior_std,
                                        double noise_std);

/// Predictive mean (n x k) and variance sn^2 + phi^T Sigma phi (n) of a fit.
Eigen::MatrixXd PredictiveMean(const BayesianLinearFit& fit, const Eigen::MatrixXd& phi);
Eigen::VectorXd PredictiveVariance(const BayesianLinearFit& fit, const Eigen::MatrixXd& phi);

/// Exact log evidence of the tempered likelihood (docs/algorithms.md 4.3), summed over action
/// dimensions; samples with w_i = 0 contribute exactly 0.
double TemperedLogEvidence(const Eigen::MatrixXd& phi, const Eigen::MatrixXd& actions,
                           const Eigen::VectorXd& weights, double prior_std, double noise_std);

/// Clips every row to [-limit, limit] per dimension.
Eigen::MatrixXd ClipActions(const Eigen::MatrixXd& actions, const Eigen::VectorXd& limit);

/// A policy that draws each action dimension from N(m(x), v(x)), v the same for every
/// dimension: the RFF policy below and the exact weighted GP (gp_policy.h).
class GaussianPolicy : public Policy {
 public:
  /// The mean of Distribution.
  virtual Eigen::MatrixXd Mean(const Eigen::MatrixXd& features) const = 0;
  /// Predictive variance, the same for every action dimension.
  virtual Eigen::VectorXd Variance(const Eigen::MatrixXd& features) const = 0;
};

/// @throws std::invalid_argument when `features` is not input_size wide, or (with explore)
/// there are fewer rngs than rows.
void CheckPolicyRows(const Eigen::MatrixXd& features, int input_size, std::span<Rng> rngs,
                     bool explore);

/// Row i of the result: mean.row(i) + row_std[i] * column_std .* z, z ~ N(0, I) from rngs[i].
Eigen::MatrixXd DrawGaussian(const Eigen::MatrixXd& mean, const Eigen::VectorXd& row_std,
                             const Eigen::VectorXd& column_std, std::span<Rng> rngs);

/// pi(a|x) = N(m(x), v(x)) per action dimension; with bound_mean, m(x) is the regression's
/// mean clipped to the action limit, so that a mean the fit puts beyond the limit still leaves
/// about half of the draws inside it.
class RffPolicy : public GaussianPolicy {
 public:
  RffPolicy(RandomFourierFeatures features, Eigen::VectorXd lengths, BayesianLinearFit fit,
            Eigen::VectorXd action_limit, bool bound_mean = false);

  int action_size() const override { return static_cast<int>(fit_.mean.cols()); }
  /// Unclipped actions: mean, or with explore a draw N(m, v) per dimension from rngs[i].
  /// @throws std::invalid_argument on a wrong feature width or fewer rngs than rows.
  Eigen::MatrixXd Act(const Eigen::MatrixXd& features, std::span<Rng> rngs,
                      bool explore) const override;
  /// Act, then clipped to the action limit.
  Eigen::MatrixXd ActClipped(const Eigen::MatrixXd& features, std::span<Rng> rngs,
                             bool explore) const;
  /// Mean (bounded with bound_mean) and predictive std (the same for every dimension) of the
  /// Gaussian the policy draws from, before the draw is clipped.
  bool Distribution(const Eigen::MatrixXd& features, Eigen::MatrixXd* mean,
                    Eigen::MatrixXd* std) const override;
  Eigen::MatrixXd Mean(const Eigen::MatrixXd& features) const override;
  Eigen::VectorXd Variance(const Eigen::MatrixXd& features) const override;

  const RandomFourierFeatures& features() const { return features_; }
  const Eigen::VectorXd& lengths() const { return lengths_; }
  const BayesianLinearFit& fit() const { return fit_; }
  const Eigen::VectorXd& action_limit() const { return action_limit_; }
  bool bound_mean() const { return bound_mean_; }

 private:
  Eigen::MatrixXd Features(const Eigen::MatrixXd& features) const;
  Eigen::MatrixXd MeanOf(const Eigen::MatrixXd& phi) const;

  RandomFourierFeatures features_;
  Eigen::VectorXd lengths_;
  BayesianLinearFit fit_;
  Eigen::VectorXd action_limit_;
  bool bound_mean_ = false;
};

/// State-independent N(0, sigma0^2) per dimension, sigma0 = std_fraction * action_limit.
class GaussianInitialPolicy : public Policy {
 public:
  GaussianInitialPolicy(Eigen::VectorXd action_limit, double std_fraction = 1.0);
  int action_size() const override { return static_cast<int>(std_.size()); }
  /// Zero with explore = false; otherwise one Normal per dimension from rngs[i].
  Eigen::MatrixXd Act(const Eigen::MatrixXd& features, std::span<Rng> rngs,
                      bool explore) const override;
  Eigen::MatrixXd ActClipped(const Eigen::MatrixXd& features, std::span<Rng> rngs,
                             bool explore) const;
  /// Mean 0 and std sigma0 at every row.
  bool Distribution(const Eigen::MatrixXd& features, Eigen::MatrixXd* mean,
                    Eigen::MatrixXd* std) const override;
  const Eigen::VectorXd& std() const { return std_; }

 private:
  Eigen::VectorXd action_limit_;
  Eigen::VectorXd std_;
};

enum class PolicyFitMethod {
  kHeldOut,   ///< weighted two-fold held-out log predictive density (default)
  kEvidence,  ///< type-II ML with the exact tempered evidence on all data
};
constexpr std::array<Spelling<PolicyFitMethod>, 2> Spellings(PolicyFitMethod) {
  return {{{PolicyFitMethod::kHeldOut, "heldout"}, {PolicyFitMethod::kEvidence, "evidence"}}};
}

/// What the policy is regressed on: the action it drew (before the world clips it, as public
/// REPS code does), the clipped action the world executed, or the executed action with the
/// ones at the limit censored (their likelihood is the tail mass beyond the limit,
/// docs/algorithms.md 4.5).
enum class PolicyTarget {
  kSampled,
  kClipped,
  kCensored,
};
constexpr std::array<Spelling<PolicyTarget>, 3> Spellings(PolicyTarget) {
  return {{{PolicyTarget::kSampled, "sampled"},
           {PolicyTarget::kClipped, "clipped"},
           {PolicyTarget::kCensored, "censored"}}};
}

/// Scale of the sample weights in the policy regression: largest weight 1 (w_i =
/// exp(delta_i / eta) with max delta = 0, the papers' form) or mean 1 (w = n p).
enum class PolicyWeightScale {
  kMax,
  kMean,
};
constexpr std::array<Spelling<PolicyWeightScale>, 2> Spellings(PolicyWeightScale) {
  return {{{PolicyWeightScale::kMean, "mean"}, {PolicyWeightScale::kMax, "max"}}};
}

/// Range of the policy's mean: free (the regression's mean, which may lie beyond the action
/// limit) or bounded (clipped to the limit before the draw).
enum class PolicyMeanRange {
  kFree,
  kBounded,
};
constexpr std::array<Spelling<PolicyMeanRange>, 2> Spellings(PolicyMeanRange) {
  return {{{PolicyMeanRange::kFree, "free"}, {PolicyMeanRange::kBounded, "bounded"}}};
}

/// Scale of the policy's prior over mean functions (sigma_p, the GP signal std): free (what the
/// held-out search chooses) or initial (at most the initial policy's std, so that at states the
/// weights leave out the policy falls back to no more than the wide initial exploration;
/// docs/algorithms.md 4.3).
enum class PolicyPrior {
  kFree,
  kInitial,
};
constexpr std::array<Spelling<PolicyPrior>, 2> Spellings(PolicyPrior) {
  return {{{PolicyPrior::kFree, "free"}, {PolicyPrior::kInitial, "initial"}}};
}

/// The acting policy of an update: the RFF approximation (the papers' form) or the exact
/// weighted GP it stands for, with the hyper-parameters the RFF search chose.
enum class PolicyKind {
  kRff,
  kGp,
};
constexpr std::array<Spelling<PolicyKind>, 2> Spellings(PolicyKind) {
  return {{{PolicyKind::kRff, "rff"}, {PolicyKind::kGp, "gp"}}};
}

struct RffPolicyOptions {
  int feature_count = 300;
  PolicyMeanRange mean_range = PolicyMeanRange::kFree;
  PolicyFitMethod method = PolicyFitMethod::kHeldOut;
  int max_evaluations = 150;
  /// Nelder-Mead's stopping rule (see EmbeddingCvOptions).
  double value_tolerance = 1e-4;
  double point_tolerance = 1e-2;
  /// sigma_n >= noise_floor_fraction * min_k action_limit_k.
  double noise_floor_fraction = 1e-3;
  /// sigma_p <= prior_std_max (infinity: only the search's box bounds it).
  double prior_std_max = std::numeric_limits<double>::infinity();
  /// Where Nelder-Mead starts: empty = (0, log std(a), log 0.5 std(a)); otherwise the theta of
  /// a previous fit (PolicyHyperParameters::theta).
  Eigen::VectorXd start;
  /// Edge of the initial simplex along each coordinate (log units).
  double initial_step = 0.5;
  /// Newton search of a censored fit: at most this many steps, until a step moves no fitted
  /// mean by more than censored_tolerance * min_k action_limit_k.
  int censored_iterations = 30;
  double censored_tolerance = 1e-6;
};

/// Chosen hyper-parameters: bandwidths l_pi = multiplier * base lengths, sigma_p, sigma_n.
struct PolicyHyperParameters {
  double length_multiplier = 1.0;
  Eigen::VectorXd lengths;
  double prior_std = 1.0;
  double noise_std = 1.0;
  /// Held-out log predictive density or log evidence at the optimum.
  double objective = 0.0;
  int evaluations = 0;
  /// The optimum in search coordinates: (log multiplier, log sigma_p, log sigma_n) of the
  /// values above, a start for the next fit.
  Eigen::VectorXd theta;
};

struct RffPolicyFit {
  std::unique_ptr<RffPolicy> policy;
  PolicyHyperParameters hyper;
  /// The final fit's regression targets (the actions, censored ones completed) and its Newton
  /// iterations.
  Eigen::MatrixXd targets;
  int censored_iterations = 0;
};

/// Fits the policy to (x, actions) with importance weights (mean 1): Nelder-Mead in log space
/// over (log multiplier, log sigma_p, log sigma_n) from (0, std(a), 0.5 std(a)), folds by
/// alternate roll-outs, then a refit on all data. Features are drawn from `seed`.
/// With `censored`, `actions` are the executed actions, those at the limit censored: both the
/// held-out density (tail mass for a censored test action) and every fit (Newton) use the censored
/// likelihood; the evidence method has no closed form then and is refused.
/// sigma_p is at most options.prior_std_max.
/// @throws std::invalid_argument when options.start is neither empty nor of size 3, or the
/// sides do not match the actions, or with censoring and the evidence method.
RffPolicyFit FitRffPolicy(const Eigen::MatrixXd& x, const Eigen::MatrixXd& actions,
                          const Eigen::VectorXd& weights, const Rollouts& rollouts,
                          const Eigen::VectorXd& base_lengths, const Eigen::VectorXd& action_limit,
                          const RffPolicyOptions& options, uint64_t seed,
                          const CensoredSides* censored = nullptr);

}  // namespace srl::runtime::learn
