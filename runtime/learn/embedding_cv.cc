#include "runtime/learn/embedding_cv.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "runtime/learn/kernels.h"
#include "runtime/learn/nelder_mead.h"
#include "runtime/learn/quasi_newton.h"

namespace srl::runtime::learn {
namespace {

// Squared distances restricted to the columns of one component, scaled by base lengths.
Eigen::MatrixXd ComponentDistances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                   const Eigen::VectorXd& lengths,
                                   const std::vector<int>& columns) {
  Eigen::MatrixXd sa(a.rows(), static_cast<Eigen::Index>(columns.size()));
  Eigen::MatrixXd sb(b.rows(), static_cast<Eigen::Index>(columns.size()));
  Eigen::VectorXd l(static_cast<Eigen::Index>(columns.size()));
  for (size_t k = 0; k < columns.size(); ++k) {
    sa.col(k) = a.col(columns[k]);
    sb.col(k) = b.col(columns[k]);
    l[k] = lengths[columns[k]];
  }
  return ScaledSquaredDistances(sa, sb, l);
}

}  // namespace

EmbeddingCvObjective::EmbeddingCvObjective(const Eigen::MatrixXd& x, const Eigen::MatrixXd& actions,
                                           const Eigen::MatrixXd& x_next, const Rollouts& rollouts,
                                           const std::vector<int>& state_group,
                                           const Eigen::VectorXd& base_state_lengths,
                                           const Eigen::VectorXd& base_action_lengths,
                                           const Eigen::MatrixXd& evaluation_states,
                                           const Eigen::VectorXd& ks_lengths,
                                           const EmbeddingCvOptions& options)
    : state_groups_(
          state_group.empty() ? 0 : *std::max_element(state_group.begin(), state_group.end()) + 1),
      state_group_(state_group),
      base_state_lengths_(base_state_lengths),
      base_action_lengths_(base_action_lengths),
      options_(options) {
  if (rollouts.count() < 2) {
    throw std::invalid_argument("learn.cv: two-fold cross-validation needs >= 2 roll-outs");
  }
  std::array<std::vector<int>, 2> members;
  for (int r = 0; r < rollouts.count(); ++r) {
    for (int i = rollouts.first(r); i <= rollouts.last(r); ++i) members[r % 2].push_back(i);
  }
  // Distance components: one per state group, then all action dimensions together.
  std::vector<std::vector<int>> state_columns(state_groups_);
  for (int d = 0; d < static_cast<int>(state_group.size()); ++d) {
    state_columns[state_group[d]].push_back(d);
  }
  std::vector<int> action_columns(actions.cols());
  for (int k = 0; k < static_cast<int>(actions.cols()); ++k) action_columns[k] = k;
  for (int f = 0; f < 2; ++f) {
    const std::vector<int>& train = members[f];
    const std::vector<int>& test = members[1 - f];
    const Eigen::MatrixXd xa = SelectRows(x, train), xt = SelectRows(x, test);
    const Eigen::MatrixXd aa = SelectRows(actions, train), at = SelectRows(actions, test);
    Fold& fold = folds_[f];
    for (int c = 0; c < state_groups_; ++c) {
      fold.train_train.push_back(ComponentDistances(xa, xa, base_state_lengths, state_columns[c]));
      fold.train_test.push_back(ComponentDistances(xa, xt, base_state_lengths, state_columns[c]));
    }
    fold.train_train.push_back(ComponentDistances(aa, aa, base_action_lengths, action_columns));
    fold.train_test.push_back(ComponentDistances(aa, at, base_action_lengths, action_columns));
    fold.eval_train = GaussianKernel(evaluation_states, SelectRows(x_next, train), ks_lengths);
    fold.eval_test = GaussianKernel(evaluation_states, SelectRows(x_next, test), ks_lengths);
  }
}

Eigen::VectorXd EmbeddingCvObjective::Start() const {
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(parameter_count());
  theta[parameter_count() - 1] = std::log(options_.lambda_start);
  return Clamp(theta);
}

Eigen::VectorXd EmbeddingCvObjective::Clamp(const Eigen::VectorXd& theta) const {
  Eigen::VectorXd out = theta;
  const int last = parameter_count() - 1;
  for (int k = 0; k < last; ++k) {
    out[k] = std::clamp(out[k], -options_.log_multiplier_bound, options_.log_multiplier_bound);
  }
  out[last] = std::clamp(out[last], std::log(options_.lambda_min), std::log(options_.lambda_max));
  return out;
}

Eigen::VectorXd EmbeddingCvObjective::LowerBound() const {
  Eigen::VectorXd lower =
      Eigen::VectorXd::Constant(parameter_count(), -options_.log_multiplier_bound);
  lower[parameter_count() - 1] = std::log(options_.lambda_min);
  return lower;
}

Eigen::VectorXd EmbeddingCvObjective::UpperBound() const {
  Eigen::VectorXd upper =
      Eigen::VectorXd::Constant(parameter_count(), options_.log_multiplier_bound);
  upper[parameter_count() - 1] = std::log(options_.lambda_max);
  return upper;
}

EmbeddingParameters EmbeddingCvObjective::Decode(const Eigen::VectorXd& theta) const {
  const Eigen::VectorXd t = Clamp(theta);
  EmbeddingParameters p;
  p.state_lengths = base_state_lengths_;
  for (int d = 0; d < static_cast<int>(state_group_.size()); ++d) {
    p.state_lengths[d] *= std::exp(t[state_group_[d]]);
  }
  p.action_lengths = base_action_lengths_ * std::exp(t[state_groups_]);
  p.lambda = std::exp(t[state_groups_ + 1]);
  return p;
}

// The fold's error and, if `gradient` is given, its derivatives by the components' log
// multipliers and by log lambda (docs/algorithms.md 3.2.1). Notation: A = K + lambda I with
// K = exp(-1/2 sum_c s_c D_c), s_c = exp(-2 theta_c), the cross kernel C = exp(-1/2 sum_c s_c
// C_c), G = K_s(E, X'_A), W = A^{-1} G^T, R = K_s(E, X'_T) - W^T C, error = ||R||_F^2.
// Then d error = 2 <M, dA> - 2 <P, dC> with P = W R and M = W (A^{-1} C R^T)^T, and
// dK/dtheta_c = K o s_c D_c, dC/dtheta_c = C o s_c C_c, dA/dlog lambda = lambda I.
double EmbeddingCvObjective::FoldError(const Fold& fold,
                                       const Eigen::VectorXd& inverse_sq_multipliers,
                                       double lambda, Eigen::VectorXd* gradient) const {
  Eigen::MatrixXd k_train = inverse_sq_multipliers[0] * fold.train_train[0];
  Eigen::MatrixXd k_cross = inverse_sq_multipliers[0] * fold.train_test[0];
  for (size_t c = 1; c < fold.train_train.size(); ++c) {
    k_train += inverse_sq_multipliers[static_cast<Eigen::Index>(c)] * fold.train_train[c];
    k_cross += inverse_sq_multipliers[static_cast<Eigen::Index>(c)] * fold.train_test[c];
  }
  k_train = (-0.5 * k_train).array().exp().matrix();
  k_cross = (-0.5 * k_cross).array().exp().matrix();
  // The factorisation gets K + lambda I; K itself is kept for the gradient.
  const Eigen::LLT<Eigen::MatrixXd> llt(
      k_train + lambda * Eigen::MatrixXd::Identity(k_train.rows(), k_train.cols()));
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  // E = || K_s(E, X'_T) - K_s(E, X'_A) (Ksa_AA + lambda I)^{-1} Ksa_AT ||_F^2.
  const Eigen::MatrixXd weights = llt.solve(fold.eval_train.transpose());  // nA x |E|
  Eigen::MatrixXd residual = fold.eval_test;
  residual.noalias() -= weights.transpose() * k_cross;
  if (gradient != nullptr) {
    Eigen::MatrixXd cross_residual(k_cross.rows(), residual.rows());  // C R^T, nA x |E|
    cross_residual.noalias() = k_cross * residual.transpose();
    const Eigen::MatrixXd solved = llt.solve(cross_residual);  // A^{-1} C R^T
    Eigen::MatrixXd m(k_train.rows(), k_train.cols());
    m.noalias() = weights * solved.transpose();
    Eigen::MatrixXd p(k_cross.rows(), k_cross.cols());
    p.noalias() = weights * residual;
    const Eigen::MatrixXd m_k = m.cwiseProduct(k_train);
    const Eigen::MatrixXd p_c = p.cwiseProduct(k_cross);
    const Eigen::Index components = static_cast<Eigen::Index>(fold.train_train.size());
    for (Eigen::Index c = 0; c < components; ++c) {
      (*gradient)[c] += 2.0 * inverse_sq_multipliers[c] *
                        (m_k.cwiseProduct(fold.train_train[c]).sum() -
                         p_c.cwiseProduct(fold.train_test[c]).sum());
    }
    (*gradient)[components] += 2.0 * lambda * m.trace();
  }
  return residual.squaredNorm();
}

double EmbeddingCvObjective::operator()(const Eigen::VectorXd& theta) const {
  const Eigen::VectorXd t = Clamp(theta);
  Eigen::VectorXd inverse_sq(state_groups_ + 1);
  for (int c = 0; c <= state_groups_; ++c) inverse_sq[c] = std::exp(-2.0 * t[c]);
  const double lambda = std::exp(t[state_groups_ + 1]);
  return FoldError(folds_[0], inverse_sq, lambda, nullptr) +
         FoldError(folds_[1], inverse_sq, lambda, nullptr);
}

double EmbeddingCvObjective::ValueAndGradient(const Eigen::VectorXd& theta,
                                              Eigen::VectorXd* gradient) const {
  const Eigen::VectorXd t = Clamp(theta);
  Eigen::VectorXd inverse_sq(state_groups_ + 1);
  for (int c = 0; c <= state_groups_; ++c) inverse_sq[c] = std::exp(-2.0 * t[c]);
  const double lambda = std::exp(t[state_groups_ + 1]);
  gradient->setZero(parameter_count());
  const double value = FoldError(folds_[0], inverse_sq, lambda, gradient) +
                       FoldError(folds_[1], inverse_sq, lambda, gradient);
  if (!std::isfinite(value)) {
    gradient->setZero();
    return std::numeric_limits<double>::infinity();
  }
  // Clamp(theta) is constant in a coordinate strictly outside the box.
  for (Eigen::Index k = 0; k < theta.size(); ++k) {
    if (theta[k] != t[k]) (*gradient)[k] = 0.0;
  }
  return value;
}

EmbeddingCvResult CrossValidateEmbedding(const Eigen::MatrixXd& x, const Eigen::MatrixXd& actions,
                                         const Eigen::MatrixXd& x_next, const Rollouts& rollouts,
                                         const std::vector<int>& state_group,
                                         const Eigen::VectorXd& base_state_lengths,
                                         const Eigen::VectorXd& base_action_lengths,
                                         const Eigen::MatrixXd& representers,
                                         const Eigen::VectorXd& ks_lengths,
                                         const EmbeddingCvOptions& options, uint64_t seed) {
  const std::vector<int> evaluation =
      SeededSubset(static_cast<int>(representers.rows()), options.evaluation_representers, seed);
  const EmbeddingCvObjective objective(x, actions, x_next, rollouts, state_group,
                                       base_state_lengths, base_action_lengths,
                                       SelectRows(representers, evaluation), ks_lengths, options);
  if (options.start.size() != 0 && options.start.size() != objective.parameter_count()) {
    throw std::invalid_argument("learn.cv: a start of " + std::to_string(options.start.size()) +
                                " parameters for a search of " +
                                std::to_string(objective.parameter_count()));
  }
  const Eigen::VectorXd start =
      options.start.size() == 0 ? objective.Start() : objective.Clamp(options.start);
  EmbeddingCvResult result;
  if (options.search == CvSearch::kQuasiNewton) {
    QuasiNewtonOptions qn;
    qn.max_evaluations = options.max_evaluations;
    qn.initial_step = options.initial_step;
    qn.gradient_tolerance = options.gradient_tolerance;
    qn.value_tolerance = options.value_change_tolerance;
    const QuasiNewtonResult best = MinimiseQuasiNewton(
        [&](const Eigen::VectorXd& theta, Eigen::VectorXd* gradient) {
          return objective.ValueAndGradient(theta, gradient);
        },
        start, objective.LowerBound(), objective.UpperBound(), qn);
    result.theta = objective.Clamp(best.point);
    result.error = best.value;
    result.evaluations = best.evaluations;
  } else {
    NelderMeadOptions nm;
    nm.max_evaluations = options.max_evaluations;
    nm.initial_step = options.initial_step;
    nm.value_tolerance = options.value_tolerance;
    nm.point_tolerance = options.point_tolerance;
    const NelderMeadResult best = MinimiseNelderMead(
        [&](const Eigen::VectorXd& theta) { return objective(theta); }, start, nm);
    result.theta = objective.Clamp(best.point);
    result.error = best.value;
    result.evaluations = best.evaluations;
  }
  result.parameters = objective.Decode(result.theta);
  return result;
}

}  // namespace srl::runtime::learn
