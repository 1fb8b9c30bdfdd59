#include "runtime/learn/npreps.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "runtime/core/config_problems.h"
#include "runtime/core/errors.h"
#include "runtime/core/random.h"
#include "runtime/learn/embedding_cv.h"
#include "runtime/learn/gp_policy.h"

namespace srl::runtime::learn {
namespace {

// Wall-clock and CPU time of consecutive stages (CPU time shows the work on a loaded machine).
class StageTimer {
 public:
  StageTimer() : start_(std::chrono::steady_clock::now()), cpu_start_(std::clock()) {}
  /// Records the seconds since construction or the previous call into `wall` and `cpu`.
  void Lap(double& wall, double& cpu) {
    const auto now = std::chrono::steady_clock::now();
    const std::clock_t cpu_now = std::clock();
    wall = std::chrono::duration<double>(now - start_).count();
    cpu = static_cast<double>(cpu_now - cpu_start_) / CLOCKS_PER_SEC;
    start_ = now;
    cpu_start_ = cpu_now;
  }
  /// As Lap, but adds to `wall` and `cpu` (a stage done in more than one piece).
  void Add(double& wall, double& cpu) {
    double w = 0.0, c = 0.0;
    Lap(w, c);
    wall += w;
    cpu += c;
  }

 private:
  std::chrono::steady_clock::time_point start_;
  std::clock_t cpu_start_;
};

void CheckFiniteRows(const Eigen::MatrixXd& m, const char* what, const char* stage) {
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    if (!m.row(i).allFinite()) {
      throw NumericalError(
          stage, std::string("non-finite ") + what + " at transition " + std::to_string(i));
    }
  }
}

void CheckBatch(const NpRepsConfig& config, const SampleBatch& batch,
                const Eigen::VectorXd& action_limit) {
  const std::vector<std::string> problems = config.Validate();
  if (!problems.empty()) throw std::invalid_argument("learn: invalid config: " + problems[0]);
  const Eigen::Index n = batch.x.rows();
  const auto size_ok =
      batch.x_next.rows() == n && batch.actions.rows() == n && batch.rewards.size() == n &&
      static_cast<Eigen::Index>(batch.rollout_id.size()) == n &&
      batch.x_next.cols() == batch.x.cols() && batch.actions.cols() == action_limit.size() && n > 0;
  if (!size_ok) {
    std::ostringstream message;
    message << "learn: inconsistent batch: x " << n << "x" << batch.x.cols() << ", x_next "
            << batch.x_next.rows() << "x" << batch.x_next.cols() << ", actions "
            << batch.actions.rows() << "x" << batch.actions.cols() << ", rewards "
            << batch.rewards.size() << ", rollout ids " << batch.rollout_id.size()
            << ", action limit " << action_limit.size();
    throw std::invalid_argument(message.str());
  }
  if (!(batch.gamma > 0.0 && batch.gamma <= 1.0)) {
    throw std::invalid_argument("learn: gamma = " + std::to_string(batch.gamma) +
                                ": must be in (0, 1]");
  }
  CheckFiniteRows(batch.x, "feature in x", "learn.kernels");
  CheckFiniteRows(batch.x_next, "feature in x_next", "learn.kernels");
  CheckFiniteRows(batch.actions, "action", "learn.kernels");
  if (batch.sampled_actions.size() > 0) {
    if (batch.sampled_actions.rows() != n || batch.sampled_actions.cols() != batch.actions.cols()) {
      throw std::invalid_argument("learn: sampled actions are " +
                                  std::to_string(batch.sampled_actions.rows()) + "x" +
                                  std::to_string(batch.sampled_actions.cols()) + ", actions " +
                                  std::to_string(n) + "x" + std::to_string(batch.actions.cols()));
    }
    CheckFiniteRows(batch.sampled_actions, "sampled action", "learn.kernels");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(batch.rewards[i])) {
      throw NumericalError("learn.dual", "non-finite reward at transition " + std::to_string(i));
    }
  }
}

// CV groups of the state dimensions: one shared multiplier, or one per image block.
std::vector<int> CvStateGroups(const FeatureLayout& layout, int dimension) {
  if (layout.is_blocked()) return layout.GroupOfDimension(dimension);
  return std::vector<int>(dimension, 0);
}

// Warm start (warm_start = on). Both searches carry theta, i.e. the k_sa and policy bandwidths
// as multipliers of the median rule, not as absolute bandwidths: the median rule follows the
// scale of the window's features (which a retrained encoder changes between updates, and the
// visited states change too), and the multiplier is what the search chooses against that
// scale; sigma_p, sigma_n (action units) and lambda carry as they are. The previous optimum
// is in the interior of the new basin but not at its bottom: the window has moved by a few
// roll-outs. The initial simplex is kWarmStep on each coordinate (a factor 1.22 on a
// bandwidth or lambda), a third of the cold CV's edge and under half the policy's: large
// against the stopping diameter (0.01), so the simplex still sees the new slope, while
// expansions (factor 2 each) reach an optimum that moved further. The evaluation budget
// bounds the search when the objective is flat along some coordinate (lambda often is).
constexpr double kWarmStep = 0.2;
constexpr int kWarmEvaluations = 45;

bool Fits(const Eigen::VectorXd& theta, Eigen::Index size) {
  return theta.size() == size && theta.allFinite();
}

EmbeddingCvOptions CvOptions(const NpRepsConfig& config, const SearchOptimum& previous,
                             Eigen::Index parameters) {
  EmbeddingCvOptions cv;
  cv.evaluation_representers = config.cv_representers;
  cv.max_evaluations = config.cv_evaluations;
  cv.search = config.cv_search;
  cv.lambda_min = config.lambda_min;
  cv.lambda_max = config.lambda_max;
  if (config.warm_start == WarmStart::kOn && Fits(previous.cv_theta, parameters)) {
    cv.start = previous.cv_theta;
    cv.initial_step = kWarmStep;
    cv.max_evaluations = std::min(config.cv_evaluations, kWarmEvaluations);
  }
  return cv;
}

RffPolicyOptions PolicyOptions(const NpRepsConfig& config, const SearchOptimum& previous,
                               const Eigen::VectorXd& action_limit) {
  RffPolicyOptions policy;
  // The initial policy's std, the widest of its dimensions (docs/algorithms.md 4.3-4.4).
  if (config.policy_prior == PolicyPrior::kInitial) {
    policy.prior_std_max =
        GaussianInitialPolicy(action_limit, config.initial_std_fraction).std().maxCoeff();
  }
  policy.feature_count = config.rff_features;
  policy.method = config.policy_fit;
  policy.noise_floor_fraction = config.noise_floor_fraction;
  policy.mean_range = config.policy_mean;
  if (config.warm_start == WarmStart::kOn && Fits(previous.policy_theta, 3)) {
    policy.start = previous.policy_theta;
    policy.initial_step = kWarmStep;
    policy.max_evaluations = std::min(policy.max_evaluations, kWarmEvaluations);
  }
  return policy;
}

void RecordDual(const DualSolution& solution, UpdateReport& report) {
  report.eta = solution.eta;
  report.kl = solution.kl;
  report.ess = solution.ess;
  report.max_feature_violation = solution.max_feature_violation;
  report.dual_value = solution.dual_value;
  report.solver_status = ToString(solution.status);
  report.solver_iterations = solution.solver_iterations;
  report.dual_accepted = true;  // SolveDual raises a dual that fails the acceptance test
  report.weights = solution.weights;
  report.bellman_rank = solution.subspace_rank;
  report.bellman_effective_rank = solution.bellman_effective_rank;
}

}  // namespace

std::string_view ToString(RepresenterSet set) { return EnumName(set); }
std::optional<RepresenterSet> ParseRepresenterSet(std::string_view text) {
  return EnumFromName<RepresenterSet>(text);
}
std::string_view ToString(HessianMode mode) { return EnumName(mode); }
std::optional<HessianMode> ParseHessianMode(std::string_view text) {
  return EnumFromName<HessianMode>(text);
}
std::string_view ToString(PolicyFitMethod method) { return EnumName(method); }
std::optional<PolicyFitMethod> ParsePolicyFitMethod(std::string_view text) {
  return EnumFromName<PolicyFitMethod>(text);
}
std::string_view ToString(PolicyTarget target) { return EnumName(target); }
std::optional<PolicyTarget> ParsePolicyTarget(std::string_view text) {
  return EnumFromName<PolicyTarget>(text);
}
std::string_view ToString(PolicyWeightScale scale) { return EnumName(scale); }
std::optional<PolicyWeightScale> ParsePolicyWeightScale(std::string_view text) {
  return EnumFromName<PolicyWeightScale>(text);
}
std::string_view ToString(PolicyPrior prior) { return EnumName(prior); }
std::optional<PolicyPrior> ParsePolicyPrior(std::string_view text) {
  return EnumFromName<PolicyPrior>(text);
}
std::string_view ToString(PolicyMeanRange range) { return EnumName(range); }
std::optional<PolicyMeanRange> ParsePolicyMeanRange(std::string_view text) {
  return EnumFromName<PolicyMeanRange>(text);
}
std::string_view ToString(PolicyStep step) { return EnumName(step); }
std::optional<PolicyStep> ParsePolicyStep(std::string_view text) {
  return EnumFromName<PolicyStep>(text);
}
std::string_view ToString(PolicyKind kind) { return EnumName(kind); }
std::optional<PolicyKind> ParsePolicyKind(std::string_view text) {
  return EnumFromName<PolicyKind>(text);
}
std::string_view ToString(CvSearch search) { return EnumName(search); }
std::optional<CvSearch> ParseCvSearch(std::string_view text) {
  return EnumFromName<CvSearch>(text);
}
std::string_view ToString(StateKernelRule rule) { return EnumName(rule); }
std::optional<StateKernelRule> ParseStateKernelRule(std::string_view text) {
  return EnumFromName<StateKernelRule>(text);
}
std::string_view ToString(WarmStart start) { return EnumName(start); }
std::optional<WarmStart> ParseWarmStart(std::string_view text) {
  return EnumFromName<WarmStart>(text);
}

std::vector<std::string> NpRepsConfig::Validate() const {
  std::vector<std::string> problems = CheckFields(*this);
  if (policy_target == PolicyTarget::kCensored && policy_fit == PolicyFitMethod::kEvidence) {
    problems.push_back(
        "policy_fit = evidence: needs policy_target = sampled or clipped (the evidence of the "
        "censored regression, the default target, has no closed form); or use policy_fit = "
        "heldout");
  }
  if (!(lambda_max >= lambda_min)) {
    problems.push_back("lambda_max = " + std::to_string(lambda_max) + ": must be >= lambda_min");
  }
  return problems;
}

UpdateResult NpRepsUpdate(const NpRepsConfig& config, const SampleBatch& batch,
                          const Eigen::VectorXd& action_limit, uint64_t seed,
                          const SearchOptimum& previous) {
  CheckBatch(config, batch, action_limit);
  const int d = static_cast<int>(batch.x.cols());
  UpdateResult result;
  UpdateReport& report = result.report;
  StageTimer timer;

  // Kernels: the median-rule lengths and the representers (Kcur / Knext / k0 once k_s is set).
  const Rollouts rollouts = SplitRollouts(batch.rollout_id);
  const uint64_t median_seed = DeriveSeed(seed, "median");
  const Eigen::VectorXd median_groups =
      MedianRuleGroupLengths(batch.x, batch.layout, 1.0, median_seed);
  const Eigen::VectorXd median_state = ExpandGroupLengths(batch.layout, d, median_groups);
  const Eigen::VectorXd median_action =
      MedianRuleGroupLengths(batch.actions, FeatureLayout{}, 1.0, median_seed);
  const Eigen::VectorXd median_ks = config.state_bandwidth_scale * median_state;
  const Eigen::MatrixXd representers =
      RepresenterStates(batch.x, batch.x_next, rollouts, config.representers);
  report.n = static_cast<int>(batch.x.rows());
  report.m = static_cast<int>(representers.rows());
  timer.Lap(report.seconds.kernels, report.cpu_seconds.kernels);

  // CV of the k_sa bandwidths and lambda: theta = (group multipliers..., action, lambda).
  const std::vector<int> cv_groups = CvStateGroups(batch.layout, d);
  const Eigen::Index cv_parameters =
      (cv_groups.empty() ? 0 : *std::max_element(cv_groups.begin(), cv_groups.end()) + 1) + 2;
  const EmbeddingCvResult chosen = CrossValidateEmbedding(
      batch.x, batch.actions, batch.x_next, rollouts, cv_groups, median_state, median_action,
      representers, median_ks, CvOptions(config, previous, cv_parameters), DeriveSeed(seed, "cv"));
  report.embedding_state_lengths = chosen.parameters.state_lengths;
  report.embedding_action_lengths = chosen.parameters.action_lengths;
  report.lambda = chosen.parameters.lambda;
  report.cv_error = chosen.error;
  report.cv_evaluations = chosen.evaluations;
  report.optimum.cv_theta = chosen.theta;
  timer.Lap(report.seconds.cv, report.cpu_seconds.cv);

  // k_s: the median rule, or its multiple with the least CV Bellman error (at the k_sa and
  // lambda just chosen, which the embedding CV scored in the median rule's k_s).
  DualSolverOptions solver;
  solver.hessian = config.hessian;
  if (config.state_kernel == StateKernelRule::kBellmanCv) {
    StateKernelCvOptions ks_cv;
    ks_cv.representers = config.representers;
    ks_cv.epsilon = config.epsilon;
    ks_cv.ridge = config.ridge;
    ks_cv.solver = solver;
    const StateKernelCvResult ks = CrossValidateStateKernel(
        {&batch.x, &batch.x_next, &batch.actions, &batch.rewards, &rollouts, batch.gamma},
        median_ks, chosen.parameters, ks_cv);
    report.state_kernel_multiplier = ks.multiplier;
    report.state_kernel_errors = ks.errors;
    timer.Add(report.seconds.cv, report.cpu_seconds.cv);
  }
  const Eigen::VectorXd ks_lengths = report.state_kernel_multiplier * median_ks;
  report.state_kernel_lengths =
      report.state_kernel_multiplier * config.state_bandwidth_scale * median_groups;
  const BellmanBlocks blocks =
      ComputeBellmanBlocks(batch.x, batch.x_next, rollouts, representers, ks_lengths);
  timer.Add(report.seconds.kernels, report.cpu_seconds.kernels);

  // Embedding and Bellman-error matrix.
  DualProblem dual;
  {
    const TransitionEmbedding embedding(batch.x, batch.actions, chosen.parameters);
    dual.bellman = BellmanErrorMatrix(embedding, blocks, batch.gamma);
  }
  dual.rewards = batch.rewards;
  dual.epsilon = config.epsilon;
  dual.ridge = config.ridge;
  timer.Lap(report.seconds.embedding, report.cpu_seconds.embedding);

  // Dual.
  const DualSolution solution = SolveDual(dual, solver);
  RecordDual(solution, report);
  timer.Lap(report.seconds.dual, report.cpu_seconds.dual);

  // Policy: regressed on the draws, the executed actions, or the executed actions with those at
  // the limit censored (docs/algorithms.md 4.5).
  const bool sampled =
      config.policy_target == PolicyTarget::kSampled && batch.sampled_actions.size() > 0;
  const Eigen::MatrixXd& target = sampled ? batch.sampled_actions : batch.actions;
  std::optional<CensoredSides> censored;
  if (config.policy_target == PolicyTarget::kCensored) {
    censored = CensoredSidesOf(batch.actions, action_limit);
  }
  const Eigen::VectorXd policy_weights =
      config.policy_weights == PolicyWeightScale::kMax
          ? Eigen::VectorXd(solution.weights / solution.weights.maxCoeff())
          : solution.weights;
  const RffPolicyOptions policy_options = PolicyOptions(config, previous, action_limit);
  RffPolicyFit fit = FitRffPolicy(batch.x, target, policy_weights, rollouts, median_state,
                                  action_limit, policy_options, DeriveSeed(seed, "rff"),
                                  censored ? &*censored : nullptr);
  // With policy_step = bounded, the fit at these hyper-parameters is pulled towards the
  // previous policy until its mean KL from it is at most epsilon (policy_step.h); the
  // regression then has one more row per state of the previous policy's roll-outs.
  AnchoredData regression{batch.x, fit.targets, policy_weights, {}};
  if (config.policy_step == PolicyStep::kBounded) {
    PolicyStepOptions step;
    step.bound = config.epsilon;
    BoundedPolicy bounded =
        BoundPolicyStep(std::move(fit.policy), batch.x, target, policy_weights,
                        censored ? &*censored : nullptr, action_limit, batch.previous,
                        policy_options, step);
    fit.policy = std::move(bounded.policy);
    report.policy_step = bounded.outcome;
    regression = std::move(bounded.data);
  }
  // The GP the RFF model approximates, at the hyper-parameters its search chose: the acting
  // policy with policy = gp, otherwise the reference the RFF policy is measured against. With
  // censoring it conditions on the RFF fit's completed targets.
  auto exact_gp = [&] {
    return std::make_unique<GpPolicy>(
        WeightedGp(regression.x, regression.targets, regression.weights, fit.hyper.lengths,
                   fit.hyper.prior_std, fit.hyper.noise_std),
        d, static_cast<int>(target.cols()), action_limit,
        config.policy_mean == PolicyMeanRange::kBounded);
  };
  if (config.policy == PolicyKind::kGp) {
    result.policy = exact_gp();
  } else {
    try {
      const GpGap gap = ComparePolicies(*fit.policy, *exact_gp(), batch.x, fit.hyper.noise_std);
      report.gp_mean_gap = gap.mean_gap;
      report.gp_std_ratio = gap.std_ratio;
    } catch (const NumericalError&) {  // a diagnostic only: the RFF policy stands
      report.gp_mean_gap = report.gp_std_ratio = std::numeric_limits<double>::quiet_NaN();
    }
    result.policy = std::move(fit.policy);
  }
  report.policy = fit.hyper;
  report.optimum.policy_theta = fit.hyper.theta;
  timer.Lap(report.seconds.policy, report.cpu_seconds.policy);
  return result;
}

}  // namespace srl::runtime::learn
