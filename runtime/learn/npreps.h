// One NP-REPS policy update (docs/algorithms.md 2-4, 6): k_s by the median rule, k_sa and lambda by
// cross-validation, the embedding and Bellman-error matrix, the dual by Ipopt, and the RFF
// policy fitted to the re-weighted samples.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/learn/dual.h"
#include "runtime/learn/embedding.h"
#include "runtime/learn/kernels.h"
#include "runtime/learn/rff_policy.h"

namespace srl::runtime::learn {

/// Language values: representers = all | states, hessian = exact | limited_memory,
/// policy_fit = heldout | evidence.
std::string_view ToString(RepresenterSet set);
std::string_view ToString(HessianMode mode);
std::string_view ToString(PolicyFitMethod method);
std::optional<RepresenterSet> ParseRepresenterSet(std::string_view text);
std::optional<HessianMode> ParseHessianMode(std::string_view text);
std::optional<PolicyFitMethod> ParsePolicyFitMethod(std::string_view text);
/// policy_target = sampled | clipped, policy_weights = max | mean.
std::string_view ToString(PolicyTarget target);
std::string_view ToString(PolicyWeightScale scale);
std::optional<PolicyTarget> ParsePolicyTarget(std::string_view text);
std::optional<PolicyWeightScale> ParsePolicyWeightScale(std::string_view text);
/// policy_mean = free | bounded, policy = rff | gp.
std::string_view ToString(PolicyMeanRange range);
std::optional<PolicyMeanRange> ParsePolicyMeanRange(std::string_view text);
std::string_view ToString(PolicyKind kind);
std::optional<PolicyKind> ParsePolicyKind(std::string_view text);

/// Where an update's two hyper-parameter searches start: off = from the median rule and fixed
/// values, every update; on = from the previous update's optima, with a smaller simplex and
/// fewer evaluations (docs/learner.md, "Warm start").
enum class WarmStart {
  kOff,
  kOn,
};
/// warm_start = off | on.
std::string_view ToString(WarmStart start);
std::optional<WarmStart> ParseWarmStart(std::string_view text);

/// Learner settings; comments name the language key. Defaults: docs/algorithms.md 10.
struct NpRepsConfig {
  double epsilon = 0.5;                                // epsilon: KL bound
  RepresenterSet representers = RepresenterSet::kAll;  // representers
  double state_bandwidth_scale = 1.0;                  // state_bandwidth: c_s of the median rule
  int cv_representers = 300;                           // cv_representers
  int cv_evaluations = 150;                            // cv_evaluations
  double lambda_min = 1e-6;                            // lambda_min
  double lambda_max = 10.0;                            // lambda_max
  double ridge = 1e-6;                                 // ridge: rho on ||alpha||^2
  HessianMode hessian = HessianMode::kExact;           // hessian
  int rff_features = 300;                              // rff_features
  PolicyFitMethod policy_fit = PolicyFitMethod::kHeldOut;  // policy_fit
  double initial_std_fraction = 1.0;                       // initial_std: sigma0 / u_max
  double noise_floor_fraction = 1e-3;                      // noise_floor: sigma_n floor / u_max
  PolicyTarget policy_target = PolicyTarget::kSampled;     // policy_target
  PolicyWeightScale policy_weights = PolicyWeightScale::kMean;  // policy_weights
  PolicyMeanRange policy_mean = PolicyMeanRange::kFree;         // policy_mean
  PolicyKind policy = PolicyKind::kRff;                         // policy
  WarmStart warm_start = WarmStart::kOn;                        // warm_start

  /// One message per problem ("epsilon = -1: must be > 0"); empty when valid.
  std::vector<std::string> Validate() const;

  /// Calls v(key, field) for every field that the experiment language sets, in order.
  template <typename Visitor>
  void Visit(Visitor&& v) {
    v("epsilon", epsilon);
    v("representers", representers);
    v("state_bandwidth", state_bandwidth_scale);
    v("cv_representers", cv_representers);
    v("cv_evaluations", cv_evaluations);
    v("lambda_min", lambda_min);
    v("lambda_max", lambda_max);
    v("ridge", ridge);
    v("hessian", hessian);
    v("rff_features", rff_features);
    v("policy_fit", policy_fit);
    v("initial_std", initial_std_fraction);
    v("noise_floor", noise_floor_fraction);
    v("policy_target", policy_target);
    v("policy_weights", policy_weights);
    v("policy_mean", policy_mean);
    v("policy", policy);
    v("warm_start", warm_start);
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
  int cv_evaluations = 0;
  PolicyHyperParameters policy;
  /// The acting policy against the exact weighted GP at the same hyper-parameters, on up to
  /// 300 window states (gp_policy.h; 0 and 1 for policy = gp).
  double gp_mean_gap = 0.0;
  double gp_std_ratio = 1.0;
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
