// One NP-REPS policy update (docs/algorithms.md 2-4, 6): k_s by the median rule, k_sa and lambda by
// cross-validation, the embedding and Bellman-error matrix, the dual by Ipopt, and the RFF
// policy fitted to the re-weighted samples.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lang/key_decl.h"
#include "runtime/core/enum_names.h"
#include "runtime/learn/dual.h"
#include "runtime/learn/embedding.h"
#include "runtime/learn/embedding_cv.h"
#include "runtime/learn/kernels.h"
#include "runtime/learn/policy_step.h"
#include "runtime/learn/rff_policy.h"
#include "runtime/learn/state_kernel_cv.h"

namespace srl::runtime::learn {

/// Language values: representers = all | states, hessian = exact | limited_memory,
/// policy_fit = heldout | evidence.
std::string_view ToString(RepresenterSet set);
std::string_view ToString(HessianMode mode);
std::string_view ToString(PolicyFitMethod method);
std::optional<RepresenterSet> ParseRepresenterSet(std::string_view text);
std::optional<HessianMode> ParseHessianMode(std::string_view text);
std::optional<PolicyFitMethod> ParsePolicyFitMethod(std::string_view text);
/// policy_target = sampled | clipped | censored, policy_weights = max | mean.
std::string_view ToString(PolicyTarget target);
std::string_view ToString(PolicyWeightScale scale);
std::optional<PolicyTarget> ParsePolicyTarget(std::string_view text);
std::optional<PolicyWeightScale> ParsePolicyWeightScale(std::string_view text);
/// policy_mean = free | bounded, policy_prior = free | initial, policy = rff | gp.
std::string_view ToString(PolicyMeanRange range);
std::optional<PolicyMeanRange> ParsePolicyMeanRange(std::string_view text);
std::string_view ToString(PolicyPrior prior);
std::optional<PolicyPrior> ParsePolicyPrior(std::string_view text);
std::string_view ToString(PolicyKind kind);
std::optional<PolicyKind> ParsePolicyKind(std::string_view text);
/// policy_step = free | bounded.
std::string_view ToString(PolicyStep step);
std::optional<PolicyStep> ParsePolicyStep(std::string_view text);

/// Where an update's two hyper-parameter searches start: off = from the median rule and fixed
/// values, every update; on = from the previous update's optima, with a smaller simplex and
/// fewer evaluations (docs/learner.md, "Warm start").
enum class WarmStart {
  kOff,
  kOn,
};
constexpr std::array<Spelling<WarmStart>, 2> Spellings(WarmStart) {
  return {{{WarmStart::kOn, "on"}, {WarmStart::kOff, "off"}}};
}
/// warm_start = off | on.
std::string_view ToString(WarmStart start);
std::optional<WarmStart> ParseWarmStart(std::string_view text);
/// cv_search = nelder_mead | quasi_newton.
std::string_view ToString(CvSearch search);
std::optional<CvSearch> ParseCvSearch(std::string_view text);
/// state_kernel = median | bellman_cv.
std::string_view ToString(StateKernelRule rule);
std::optional<StateKernelRule> ParseStateKernelRule(std::string_view text);

/// Learner settings, the keys of `learner npreps` (declared in Visit). Defaults:
/// docs/algorithms.md 10. The roll-out counts and the window are the run loop's; NpRepsUpdate
/// reads the rest.
struct NpRepsConfig {
  double epsilon = 0.5;  // KL bound
  int initial_rollouts = 30;
  int rollouts = 10;  // per iteration
  int keep = 3;       // iterations in the data window
  RepresenterSet representers = RepresenterSet::kAll;
  double state_bandwidth_scale = 1.0;  // c_s of the median rule
  StateKernelRule state_kernel = StateKernelRule::kMedian;
  int cv_representers = 300;
  int cv_evaluations = 150;
  CvSearch cv_search = CvSearch::kNelderMead;
  double lambda_min = 1e-6;
  double lambda_max = 10.0;
  double ridge = 1e-6;  // rho on ||alpha||^2
  HessianMode hessian = HessianMode::kExact;
  int rff_features = 300;
  PolicyFitMethod policy_fit = PolicyFitMethod::kHeldOut;
  double initial_std_fraction = 2.0;   // sigma0 / u_max (docs/algorithms.md 4.4)
  double noise_floor_fraction = 1e-3;  // sigma_n floor / u_max
  PolicyTarget policy_target = PolicyTarget::kCensored;
  PolicyWeightScale policy_weights = PolicyWeightScale::kMean;
  PolicyMeanRange policy_mean = PolicyMeanRange::kFree;
  PolicyPrior policy_prior = PolicyPrior::kFree;
  PolicyKind policy = PolicyKind::kRff;
  PolicyStep policy_step = PolicyStep::kFree;
  WarmStart warm_start = WarmStart::kOn;

  /// One message per problem ("epsilon = -1: must be > 0"); empty when valid.
  std::vector<std::string> Validate() const;

  /// The language keys of `learner npreps` (after `features`): v(declaration, member) for
  /// each, in order.
  template <typename Visitor>
  void Visit(Visitor&& v) {
    using lang::Dimension;
    using lang::KeyDecl;
    v(KeyDecl("epsilon", "KL bound of each policy update").Positive(), epsilon);
    v(KeyDecl("initial_rollouts", "roll-outs of the wide initial policy")
          .In(Dimension::Rollouts())
          .Min(1),
      initial_rollouts);
    v(KeyDecl("rollouts", "roll-outs collected per iteration").In(Dimension::Rollouts()).Min(1),
      rollouts);
    v(KeyDecl("keep", "data window: the most recent iterations kept")
          .In(Dimension::Iterations())
          .Min(1),
      keep);
    v(KeyDecl("representers", "value-function representers: all (x and x') or states (x only)"),
      representers);
    v(KeyDecl("state_bandwidth", "scale c_s of the median-rule state kernel bandwidth").Positive(),
      state_bandwidth_scale);
    v(KeyDecl("state_kernel",
              "k_s bandwidths: median (c_s x the median rule) or bellman_cv (c_s x the median "
              "rule x the multiplier in 2^(k/2), k = -3..3, with the least two-fold "
              "cross-validated mean squared Bellman error, AIS)")
          .HashedWhenSet(),
      state_kernel);
    v(KeyDecl("cv_representers", "representers evaluated by the embedding cross-validation").Min(1),
      cv_representers);
    v(KeyDecl("cv_evaluations",
              "evaluations of the embedding cross-validation's search, at most (value-and-"
              "gradient pairs with cv_search = quasi_newton)")
          .Min(1),
      cv_evaluations);
    v(KeyDecl("cv_search",
              "minimiser of the embedding cross-validation: nelder_mead (on values) or "
              "quasi_newton (box-constrained BFGS on the analytic gradient, like the papers' "
              "toolbox)")
          .HashedWhenSet(),
      cv_search);
    v(KeyDecl("lambda_min", "lower bound of the embedding regulariser").Positive(), lambda_min);
    v(KeyDecl("lambda_max", "upper bound of the embedding regulariser").Positive(), lambda_max);
    v(KeyDecl("ridge", "ridge rho on the value-function weights alpha").NonNegative(), ridge);
    v(KeyDecl("hessian", "Ipopt Hessian: exact or limited_memory"), hessian);
    v(KeyDecl("rff_features", "random Fourier features of the policy").Min(1), rff_features);
    v(KeyDecl("policy_fit", "policy hyper-parameters: heldout (2-fold CV) or evidence"),
      policy_fit);
    v(KeyDecl("initial_std", "std of the initial policy, as a fraction of the action limit")
          .Fraction()
          .Shown("200 %")
          .Positive(),
      initial_std_fraction);
    v(KeyDecl("noise_floor", "smallest policy noise std, as a fraction of the action limit")
          .Fraction()
          .Shown("0.1 %")
          .Min(0.0, false)
          .Max(1.0),
      noise_floor_fraction);
    v(KeyDecl("policy_target",
              "action the policy is regressed on: sampled (the policy's draw before clipping), "
              "clipped (what the world executed) or censored (what the world executed, an "
              "action at the limit entering as the mass at or beyond it)"),
      policy_target);
    v(KeyDecl("policy_weights",
              "scale of the policy regression's sample weights: mean (w = n p) or max "
              "(largest weight 1, the papers' exp(delta / eta))"),
      policy_weights);
    v(KeyDecl("policy_mean",
              "range of the policy's mean: free (the regression's mean) or bounded (clipped to "
              "the action limit, so draws stay on both sides of it)"),
      policy_mean);
    v(KeyDecl("policy_prior",
              "prior std sigma_p of the policy's mean function: free (the held-out search's "
              "choice) or initial (at most the initial policy's std)")
          .HashedWhenSet(),
      policy_prior);
    v(KeyDecl("policy",
              "acting policy: rff (random Fourier features, the papers' form) or gp (the exact "
              "weighted GP it approximates, at the same hyper-parameters)"),
      policy);
    v(KeyDecl("policy_step",
              "how far an update may move the fitted policy: free (the papers' weighted fit) or "
              "bounded (its mean KL from the previous policy, over the states that policy "
              "visited, at most epsilon)")
          .HashedWhenSet(),
      policy_step);
    v(KeyDecl("warm_start",
              "start of each update's two hyper-parameter searches: on (the previous update's "
              "optima, smaller simplex, fewer evaluations) or off (median rule and fixed values)"),
      warm_start);
  }
};

/// The learner's data window: n transitions, one per row.
struct SampleBatch {
  Eigen::MatrixXd x;        ///< n x d features of s_i
  Eigen::MatrixXd x_next;   ///< n x d features of s'_i
  Eigen::MatrixXd actions;  ///< n x k clipped commanded actions (what k_sa and the reward see)
  /// n x k actions the policy drew before clipping (the regression target with
  /// policy_target = sampled); empty = the clipped actions.
  Eigen::MatrixXd sampled_actions;
  Eigen::VectorXd rewards;  ///< n
  /// The policy being updated, where it acted (the window's newest roll-outs) and the Gaussian
  /// it drew from there; empty when unknown. Read with policy_step = bounded.
  PolicyAnchor previous;
  /// Roll-out of each transition; a roll-out's transitions are contiguous and in time order,
  /// so its first transition's x is the roll-out's initial state.
  std::vector<int> rollout_id;
  /// 1 - reset probability.
  double gamma = 0.98;
  /// Bandwidth sharing of the feature dimensions (raw images: {400, 400}).
  FeatureLayout layout;
};

/// The optima of an update's two hyper-parameter searches in their search coordinates:
/// cv_theta = (log k_sa multipliers of the median rule..., log lambda) (EmbeddingCvResult),
/// policy_theta = (log multiplier, log sigma_p, log sigma_n) (PolicyHyperParameters). Empty
/// vectors: no previous update.
struct SearchOptimum {
  Eigen::VectorXd cv_theta;
  Eigen::VectorXd policy_theta;
};

struct StageSeconds {
  double kernels = 0.0;
  double cv = 0.0;
  double embedding = 0.0;
  double dual = 0.0;
  double policy = 0.0;
};

struct UpdateReport {
  double eta = 0.0;
  double kl = 0.0;
  double ess = 0.0;
  double max_feature_violation = 0.0;
  double dual_value = 0.0;
  std::string solver_status;
  int solver_iterations = 0;
  bool dual_accepted = false;
  /// k_s bandwidths (per group: dimension or block), k_sa state and action bandwidths
  /// (per dimension), lambda, the CV error and its evaluation count.
  Eigen::VectorXd state_kernel_lengths;
  Eigen::VectorXd embedding_state_lengths;
  Eigen::VectorXd embedding_action_lengths;
  double lambda = 0.0;
  double cv_error = 0.0;
  /// state_kernel = bellman_cv: the multiplier chosen (1 with median) and the held-out mean
  /// squared Bellman error of each candidate (empty with median).
  double state_kernel_multiplier = 1.0;
  Eigen::VectorXd state_kernel_errors;
  int cv_evaluations = 0;
  PolicyHyperParameters policy;
  /// The acting policy against the exact weighted GP at the same hyper-parameters, on up to
  /// 300 window states (gp_policy.h; 0 and 1 for policy = gp).
  double gp_mean_gap = 0.0;
  double gp_std_ratio = 1.0;
  /// policy_step = bounded: what the bound did (left at its defaults with free).
  PolicyStepOutcome policy_step;
  /// Both searches' optima, the `previous` of the next update with warm_start = on.
  SearchOptimum optimum;
  /// Dimension of the dual's subspace and D's effective rank (DualSolution).
  int bellman_rank = 0;
  double bellman_effective_rank = 0.0;
  /// Importance weights w = n p (mean 1).
  Eigen::VectorXd weights;
  int n = 0;
  int m = 0;
  /// Wall-clock and process CPU seconds per stage (not part of the determinism guarantee).
  StageSeconds seconds;
  StageSeconds cpu_seconds;
};

struct UpdateResult {
  std::unique_ptr<GaussianPolicy> policy;  ///< a RffPolicy, or a GpPolicy with policy = gp
  UpdateReport report;
};

/// One NP-REPS update. Same config, batch and seed give a bit-identical policy and report
/// (timings aside); RFF features are drawn from `seed`, so a run that passes the same seed
/// every iteration keeps its features fixed. With warm_start = on, each search whose
/// `previous` optimum is given (of the right size; report.optimum of the previous update)
/// starts there; with off, or without it, `previous` is ignored.
/// @throws NumericalError naming the stage ("learn.kernels" for non-finite features or actions,
/// "learn.dual" for non-finite rewards or a failed dual, "learn.embedding", "learn.policy").
/// @throws std::invalid_argument on inconsistent sizes, an invalid config or < 2 roll-outs.
UpdateResult NpRepsUpdate(const NpRepsConfig& config, const SampleBatch& batch,
                          const Eigen::VectorXd& action_limit, uint64_t seed,
                          const SearchOptimum& previous = {});

}  // namespace srl::runtime::learn
