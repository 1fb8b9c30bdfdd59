// A bound on how far the fitted policy moves from the policy being updated (learner key
// policy_step = bounded, docs/algorithms.md 4.6). REPS bounds the KL of the re-weighted sample
// distribution by epsilon; the weighted fit that turns it into a policy is not bounded and can
// move much further. With the bound, the fit's mean is penalised by nu times the mean KL
// from the previous policy over the states it visited, nu the smallest multiplier that brings
// that KL to epsilon (the Lagrangian of a KL-constrained M-step, as in MPO; not in the papers).
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>

#include "runtime/core/component.h"
#include "runtime/core/enum_names.h"
#include "runtime/learn/censored_regression.h"
#include "runtime/learn/rff_policy.h"

namespace srl::runtime::learn {

/// How far one update may move the fitted policy: free (the papers' weighted fit) or bounded
/// (its mean KL from the previous policy at most epsilon).
enum class PolicyStep {
  kFree,
  kBounded,
};
constexpr std::array<Spelling<PolicyStep>, 2> Spellings(PolicyStep) {
  return {{{PolicyStep::kFree, "free"}, {PolicyStep::kBounded, "bounded"}}};
}

/// KL(N(m1, s1^2) || N(m0, s0^2)) per row, summed over columns.
Eigen::VectorXd GaussianKl(const Eigen::MatrixXd& m1, const Eigen::MatrixXd& s1,
                           const Eigen::MatrixXd& m0, const Eigen::MatrixXd& s0);

/// The policy an update starts from, where it acted: the states of the roll-outs it drew
/// (x, rows x d) and the Gaussian it drew from there (mean, std: rows x k, before clipping).
struct PolicyAnchor {
  Eigen::MatrixXd x;
  Eigen::MatrixXd mean;
  Eigen::MatrixXd std;

  bool empty() const { return x.rows() == 0; }
};

/// Mean over the anchor's states of KL(policy || anchor); NaN when the policy does not
/// describe its distribution or the anchor is empty.
double MeanKlFrom(const Policy& policy, const PolicyAnchor& anchor);

/// The regression data of a bounded fit: the window's samples followed by one row per anchor
/// state, whose target is the previous mean (censored sides 0: it is exact). The anchor rows
/// weigh `multiplier` times the samples together, row j in proportion to the mean over action
/// dimensions of 1 / s_jk^2, so that their weighted squared errors are a multiple of the mean
/// part of the mean KL: nu = multiplier is the KL's Lagrange multiplier up to a fixed factor.
struct AnchoredData {
  Eigen::MatrixXd x;
  Eigen::MatrixXd targets;
  Eigen::VectorXd weights;
  CensoredSides sides;  // empty without censoring
};
AnchoredData AnchorRows(const Eigen::MatrixXd& x, const Eigen::MatrixXd& targets,
                        const Eigen::VectorXd& weights, const CensoredSides* censored,
                        const PolicyAnchor& anchor, double multiplier);

struct PolicyStepOptions {
  /// The bound on the mean KL (the dual's epsilon).
  double bound = 0.5;
  /// Stop when the KL lies in [(1 - tolerance) bound, bound].
  double tolerance = 0.1;
  /// nu (the anchors' weight over the samples') is searched in [min, max].
  double min_multiplier = 1e-4;
  double max_multiplier = 1e6;
  int max_fits = 30;
};

/// What a bounded step did.
struct PolicyStepOutcome {
  /// The KL of the unbounded fit and of the returned policy; nu (0: the bound did not bind).
  double free_kl = 0.0;
  double kl = 0.0;
  double multiplier = 0.0;
  /// Regressions solved after the free one; false when even the largest nu leaves the KL
  /// above the bound (the noise's change alone exceeds it): the policy at that nu is returned.
  int fits = 0;
  bool reached = true;
};

struct BoundedPolicy {
  std::unique_ptr<RffPolicy> policy;
  PolicyStepOutcome outcome;
  /// The regression data at the returned nu (the window's rows only when it did not bind) and
  /// the fit's completed targets on them, for the exact GP the policy is compared with.
  AnchoredData data;
};

/// Bounds `fitted` (FitRffPolicy's policy on x, targets, weights, censored) to
/// options.bound: if its KL from the anchor exceeds the bound, refits it at the same features,
/// bandwidths, sigma_p and sigma_n on AnchorRows(nu), nu found by a safeguarded secant search
/// on log KL against log nu.
/// @throws NumericalError("learn.policy") when a refit fails.
BoundedPolicy BoundPolicyStep(std::unique_ptr<RffPolicy> fitted, const Eigen::MatrixXd& x,
                              const Eigen::MatrixXd& targets, const Eigen::VectorXd& weights,
                              const CensoredSides* censored, const Eigen::VectorXd& action_limit,
                              const PolicyAnchor& anchor, const RffPolicyOptions& fit_options,
                              const PolicyStepOptions& options);

}  // namespace srl::runtime::learn
