// One row of a run's learning curve, and its CSV form. Everything in curve.csv is a
// deterministic function of the seed and the inputs; wall-clock timings go to timings.csv.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace srl::runtime {

struct IterationRecord {
  int iteration = 0;  // 0 = the initial exploration policy
  int rollouts = 0;   // roll-outs collected before this evaluation (the curve's x axis)
  int samples = 0;    // transitions in the data window of this update (0 for iteration 0)
  double eval_reward = 0.0;       // stochastic policy: pooled reward per step
  double eval_reward_std = 0.0;   // std over evaluation roll-outs of their reward per step
  double eval_mean_policy_reward = 0.0;  // mean policy (no exploration): reward per step
  double eval_mean_steps = 0.0;   // average evaluation roll-out length
  // NP-REPS update (absent for iteration 0)
  double kl = 0.0;
  double eta = 0.0;
  double ess = 0.0;
  double feature_violation = 0.0;
  double dual_value = 0.0;
  std::string solver_status;
  int solver_iterations = 0;
  double lambda = 0.0;
  // Exploration diagnostics of the update (docs/learner.md, "Diagnostics")
  double policy_noise_std = 0.0;   // sigma_n of the new policy
  double policy_prior_std = 0.0;   // its sigma_p (prior std of the mean function)
  double policy_std_mean = 0.0;    // its predictive std over the window's states
  double policy_std_min = 0.0;
  double policy_std_max = 0.0;
  double at_limit = 0.0;           // fraction of window actions sampled at or past the limit
  double policy_kl = 0.0;          // mean KL(new || previous) over the previous policy's states
  double gp_mean_gap = 0.0;        // RFF policy vs the exact GP: mean |dm| / sigma_n
  double gp_std_ratio = 0.0;       // and mean sqrt(v_rff / v_gp)
  std::string state_lengths;       // k_s bandwidths per group, space-separated
  std::string embedding_lengths;   // k_sa bandwidths (state dimensions, then actions), ditto
  int bellman_rank = 0;            // dimension of the dual's subspace
  double bellman_effective_rank = 0.0;
  // Encoder refit (absent when the encoder is not trained at this iteration)
  double encoder_loss = 0.0;
  double encoder_reconstruction = 0.0;
};

struct StageTimes {
  int iteration = 0;
  double encoder_s = 0, kernels_s = 0, cv_s = 0, embedding_s = 0, dual_s = 0, policy_s = 0,
         evaluate_s = 0, collect_s = 0;
  // Objective evaluations of the update's two hyper-parameter searches (the embedding CV and
  // the policy fit): their cost in a unit that does not depend on the machine's load.
  int cv_evaluations = 0, policy_evaluations = 0;
};

/// CSV with a header row; numbers in the shortest form that reads back to the same double.
std::string CurveCsv(const std::vector<IterationRecord>& records);
/// Parses CurveCsv output; nullopt (with *error set) on any malformed line.
std::optional<std::vector<IterationRecord>> ParseCurveCsv(const std::string& text,
                                                          std::string* error);
std::string TimingsCsv(const std::vector<StageTimes>& times);

/// Shortest decimal text that parses back to exactly `value` ("nan", "inf" for non-finite).
std::string FormatDouble(double value);

}  // namespace srl::runtime
