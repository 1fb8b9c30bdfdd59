// Two-fold cross-validation by roll-out of the k_sa bandwidths and lambda of the transition
// embedding (docs/algorithms.md 3.2), minimising E_A->T + E_T->A in log space, by Nelder-Mead or
// by box-constrained BFGS on its analytic gradient.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "runtime/core/enum_names.h"
#include "runtime/learn/embedding.h"

namespace srl::runtime::learn {

/// How the CV is minimised: Nelder-Mead on values (the default), or quasi-Newton (BFGS on the
/// analytic gradient, in the box of Clamp, as the papers' toolbox does with `fminunc`).
enum class CvSearch {
  kNelderMead,
  kQuasiNewton,
};
constexpr std::array<Spelling<CvSearch>, 2> Spellings(CvSearch) {
  return {{{CvSearch::kNelderMead, "nelder_mead"}, {CvSearch::kQuasiNewton, "quasi_newton"}}};
}

struct EmbeddingCvOptions {
  CvSearch search = CvSearch::kNelderMead;
  int evaluation_representers = 300;
  int max_evaluations = 150;
  double lambda_min = 1e-6;
  double lambda_max = 10.0;
  double lambda_start = 1e-2;
  /// Nelder-Mead stops when the simplex values agree to value_tolerance (relative) and its
  /// diameter is below point_tolerance (log units; 0.01 = bandwidths and lambda to 1 %).
  double value_tolerance = 1e-4;
  double point_tolerance = 1e-2;
  /// Bandwidth multipliers stay within exp(+-bound) of the median rule.
  double log_multiplier_bound = 6.0;
  /// Quasi-Newton stops when the projected gradient's max-norm is below
  /// gradient_tolerance * max(1, error) (per log unit: a 1 % change of any parameter changes
  /// the error by under 1e-6 of itself, to first order), or when a step lowers the error by
  /// less than value_change_tolerance * max(1, error).
  double gradient_tolerance = 1e-4;
  double value_change_tolerance = 1e-9;
  /// Where the search starts: empty = Start() (the median rule and lambda_start); a theta of
  /// parameter_count() entries (a previous optimum) is clamped into the box and used instead.
  Eigen::VectorXd start;
  /// Edge of the initial simplex along each coordinate (log units); for quasi-Newton, the
  /// max-norm of its first step (steepest descent, before any curvature is known).
  double initial_step = 0.7;
};

/// The CV error as a function of theta = (log state-group multipliers..., log action multiplier,
/// log lambda). k_sa state bandwidth of dimension d = base_state_lengths[d] *
/// exp(theta[group[d]]); action bandwidths = base_action_lengths * exp(theta[groups]).
/// Folds: alternate roll-outs (even roll-outs fold 0, odd fold 1).
class EmbeddingCvObjective {
 public:
  /// `evaluation_states` (E x d) are the representers xt_j at which k_s(xt_j, .) is evaluated;
  /// `ks_lengths` are the fixed k_s bandwidths. @throws std::invalid_argument with < 2 roll-outs.
  EmbeddingCvObjective(const Eigen::MatrixXd& x, const Eigen::MatrixXd& actions,
                       const Eigen::MatrixXd& x_next, const Rollouts& rollouts,
                       const std::vector<int>& state_group,
                       const Eigen::VectorXd& base_state_lengths,
                       const Eigen::VectorXd& base_action_lengths,
                       const Eigen::MatrixXd& evaluation_states, const Eigen::VectorXd& ks_lengths,
                       const EmbeddingCvOptions& options = {});

  int parameter_count() const { return state_groups_ + 2; }
  /// theta at the median rule and lambda_start.
  Eigen::VectorXd Start() const;
  /// theta projected into the box (lambda range, multiplier bound).
  Eigen::VectorXd Clamp(const Eigen::VectorXd& theta) const;
  EmbeddingParameters Decode(const Eigen::VectorXd& theta) const;
  /// E_A->T + E_T->A at Clamp(theta); +infinity if a fold's Cholesky fails.
  double operator()(const Eigen::VectorXd& theta) const;
  /// The same value, and its gradient by theta in *gradient (docs/algorithms.md 3.2.1), from
  /// the same factorisation per fold. Coordinates of theta strictly outside the box get 0 (the
  /// clamped objective is constant there); on the box and inside it, the gradient of the
  /// error at Clamp(theta), one-sided at a bound. A failed Cholesky: +infinity, gradient 0.
  double ValueAndGradient(const Eigen::VectorXd& theta, Eigen::VectorXd* gradient) const;
  /// The box Clamp projects into, in theta's coordinates.
  Eigen::VectorXd LowerBound() const;
  Eigen::VectorXd UpperBound() const;

 private:
  struct Fold {
    std::vector<Eigen::MatrixXd> train_train;  // per distance component, nA x nA
    std::vector<Eigen::MatrixXd> train_test;   // per distance component, nA x nT
    Eigen::MatrixXd eval_train;                // k_s(E, X'_A), |E| x nA
    Eigen::MatrixXd eval_test;                 // k_s(E, X'_T), |E| x nT
  };
  // Adds the fold's gradient to *gradient unless it is null.
  double FoldError(const Fold& fold, const Eigen::VectorXd& inverse_sq_multipliers, double lambda,
                   Eigen::VectorXd* gradient) const;

  int state_groups_;
  std::vector<int> state_group_;
  Eigen::VectorXd base_state_lengths_;
  Eigen::VectorXd base_action_lengths_;
  EmbeddingCvOptions options_;
  std::array<Fold, 2> folds_;
};

struct EmbeddingCvResult {
  EmbeddingParameters parameters;
  Eigen::VectorXd theta;
  double error = 0.0;
  /// Objective evaluations: values for Nelder-Mead, value-and-gradient pairs for quasi-Newton.
  int evaluations = 0;
};

/// Runs the CV. Unblocked layouts share one multiplier over all state dimensions; blocked
/// layouts get one per block. The evaluation subset of the representers is drawn from `seed`.
/// @throws std::invalid_argument when options.start is neither empty nor of parameter_count().
EmbeddingCvResult CrossValidateEmbedding(const Eigen::MatrixXd& x, const Eigen::MatrixXd& actions,
                                         const Eigen::MatrixXd& x_next, const Rollouts& rollouts,
                                         const std::vector<int>& state_group,
                                         const Eigen::VectorXd& base_state_lengths,
                                         const Eigen::VectorXd& base_action_lengths,
                                         const Eigen::MatrixXd& representers,
                                         const Eigen::VectorXd& ks_lengths,
                                         const EmbeddingCvOptions& options, uint64_t seed);

}  // namespace srl::runtime::learn
