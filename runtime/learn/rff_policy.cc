#include "runtime/learn/rff_policy.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "runtime/core/errors.h"
#include "runtime/learn/censored_regression.h"
#include "runtime/learn/embedding.h"
#include "runtime/learn/kernels.h"
#include "runtime/learn/nelder_mead.h"

namespace srl::runtime::learn {
namespace {

constexpr double kLogTwoPi = 1.8378770664093453;  // log(2 pi)

// The censored samples of a fit (policy_target = censored): which targets lie at the action
// limit, and how the Newton search for the censored MAP stops.
struct Censoring {
  const CensoredSides* sides = nullptr;  // null: every target observed exactly
  Eigen::VectorXd limit;
  CensoredMapOptions map;
};

Censoring MakeCensoring(const CensoredSides* sides, const Eigen::VectorXd& limit,
                        const RffPolicyOptions& options) {
  Censoring out;
  if (sides == nullptr) return out;
  out.sides = sides;
  out.limit = limit;
  out.map.max_newton = options.censored_iterations;
  out.map.tolerance = options.censored_tolerance * limit.minCoeff();
  return out;
}

// Cholesky of A = Phi^T W Phi / sn^2 + I / sp^2 and the posterior mean A^{-1} Phi^T W a / sn^2;
// with censoring, the mean is the censored MAP (docs/algorithms.md 4.5), found by Newton from
// that mean with A as the preconditioner.
struct Posterior {
  Eigen::LLT<Eigen::MatrixXd> factor;
  Eigen::MatrixXd mean;
  Eigen::MatrixXd targets;  // the actions, censored ones completed (E-step at the mean)
  int iterations = 0;       // Newton iterations (0 without censoring)
  bool ok = false;
};

Posterior FactorPosterior(const Eigen::MatrixXd& phi, const Eigen::MatrixXd& actions,
                          const Eigen::VectorXd& weights, double prior_std, double noise_std,
                          const Censoring& censoring = {}) {
  const double noise_var = noise_std * noise_std;
  const Eigen::Index f = phi.cols();
  const Eigen::MatrixXd root_weighted = phi.array().colwise() * weights.array().sqrt();
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(f, f) / (prior_std * prior_std);
  a.selfadjointView<Eigen::Lower>().rankUpdate(root_weighted.transpose(), 1.0 / noise_var);
  Posterior out;
  out.factor.compute(a);  // reads the lower triangle only
  out.ok = out.factor.info() == Eigen::Success && a.allFinite();
  if (!out.ok) return out;
  const Eigen::MatrixXd weighted = phi.array().colwise() * weights.array();
  out.targets = actions;
  out.mean = out.factor.solve(weighted.transpose() * out.targets) / noise_var;
  if (censoring.sides != nullptr && out.mean.allFinite()) {
    CensoredMap map =
        CensoredRegressionMap(phi, actions, weights, *censoring.sides, censoring.limit, prior_std,
                              noise_std, out.factor, out.mean, censoring.map);
    out.mean = std::move(map.mean);
    out.targets = std::move(map.targets);
    out.iterations = map.newton_iterations;
  }
  out.ok = out.mean.allFinite();
  return out;
}

// Theta of the policy search -> (multiplier, sigma_p, sigma_n), inside a generous box.
struct PolicyParameterBox {
  double noise_floor;
  double prior_max;
  std::array<double, 3> centre;

  std::array<double, 3> Decode(const Eigen::VectorXd& theta) const {
    std::array<double, 3> out;
    for (int k = 0; k < 3; ++k)
      out[k] = std::exp(std::clamp(theta[k], centre[k] - 8, centre[k] + 8));
    out[1] = std::min(out[1], prior_max);
    out[2] = std::max(out[2], noise_floor);
    return out;
  }
};

double HeldOutLogDensity(const RandomFourierFeatures& rff, const Eigen::MatrixXd& projection,
                         const Eigen::MatrixXd& actions, const Eigen::VectorXd& weights,
                         const std::array<std::vector<int>, 2>& folds,
                         const std::array<double, 3>& hyper, const Censoring& censoring) {
  const Eigen::MatrixXd phi = rff.FromProjection(projection, 1.0 / hyper[0]);
  double total = 0.0;
  for (int f = 0; f < 2; ++f) {
    const std::vector<int>& train = folds[1 - f];
    const std::vector<int>& test = folds[f];
    const Eigen::MatrixXd phi_train = SelectRows(phi, train);
    const Eigen::MatrixXd phi_test = SelectRows(phi, test);
    Eigen::VectorXd w_train(static_cast<Eigen::Index>(train.size()));
    for (size_t i = 0; i < train.size(); ++i)
      w_train[static_cast<Eigen::Index>(i)] = weights[train[i]];
    CensoredSides train_sides;
    Censoring train_censoring = censoring;
    if (censoring.sides != nullptr) {
      train_sides.resize(static_cast<Eigen::Index>(train.size()), actions.cols());
      for (size_t i = 0; i < train.size(); ++i)
        train_sides.row(static_cast<Eigen::Index>(i)) = censoring.sides->row(train[i]);
      train_censoring.sides = &train_sides;
    }
    const Posterior posterior = FactorPosterior(phi_train, SelectRows(actions, train), w_train,
                                                hyper[1], hyper[2], train_censoring);
    if (!posterior.ok) return -std::numeric_limits<double>::infinity();
    // v = sn^2 + phi^T A^{-1} phi = sn^2 + ||L^{-1} phi||^2.
    const Eigen::MatrixXd mean = phi_test * posterior.mean;
    const Eigen::MatrixXd half =
        posterior.factor.matrixL().solve(Eigen::MatrixXd(phi_test.transpose()));
    const Eigen::VectorXd var =
        (half.colwise().squaredNorm().array() + hyper[2] * hyper[2]).matrix().transpose();
    for (size_t i = 0; i < test.size(); ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      const double w = weights[test[i]];
      if (w == 0.0) continue;
      if (censoring.sides == nullptr) {
        const double sq = (actions.row(test[i]) - mean.row(row)).squaredNorm();
        total += w * (-0.5 * static_cast<double>(actions.cols()) * (kLogTwoPi + std::log(var[row])) -
                      0.5 * sq / var[row]);
        continue;
      }
      for (Eigen::Index k = 0; k < actions.cols(); ++k) {
        total += w * CensoredLogLikelihood(actions(test[i], k), (*censoring.sides)(test[i], k),
                                           censoring.limit[k], mean(row, k), var[row]);
      }
    }
  }
  return total;
}

}  // namespace

void CheckPolicyRows(const Eigen::MatrixXd& features, int input_size, std::span<Rng> rngs, bool explore) {
  if (features.cols() != input_size) {
    throw std::invalid_argument("learn.policy: features have " + std::to_string(features.cols()) +
                                " columns, policy expects " + std::to_string(input_size));
  }
  if (explore && static_cast<Eigen::Index>(rngs.size()) < features.rows()) {
    throw std::invalid_argument("learn.policy: " + std::to_string(rngs.size()) + " rngs for " +
                                std::to_string(features.rows()) + " rows");
  }
}

Eigen::MatrixXd DrawGaussian(const Eigen::MatrixXd& mean, const Eigen::VectorXd& row_std,
                             const Eigen::VectorXd& column_std, std::span<Rng> rngs) {
  Eigen::MatrixXd out = mean;
  for (Eigen::Index i = 0; i < out.rows(); ++i) {
    for (Eigen::Index k = 0; k < out.cols(); ++k) {
      const double noise = Normal(rngs[static_cast<size_t>(i)], 0.0, 1.0);
      out(i, k) += row_std[i] * column_std[k] * noise;
    }
  }
  return out;
}

RandomFourierFeatures::RandomFourierFeatures(int input_size, int feature_count, uint64_t seed) {
  Rng rng(seed);
  z_.resize(input_size, feature_count);
  b_.resize(feature_count);
  // Feature k draws its d normals, then its phase, so adding features keeps the first ones.
  for (int k = 0; k < feature_count; ++k) {
    for (int d = 0; d < input_size; ++d) z_(d, k) = Normal(rng, 0.0, 1.0);
    b_[k] = UniformReal(rng, 0.0, 2.0 * std::numbers::pi);
  }
}

Eigen::MatrixXd RandomFourierFeatures::Project(const Eigen::MatrixXd& x,
                                               const Eigen::VectorXd& lengths) const {
  if (x.cols() != z_.rows() || lengths.size() != z_.rows()) {
    throw std::invalid_argument("learn.policy: features of width " + std::to_string(x.cols()) +
                                " for a map of width " + std::to_string(z_.rows()));
  }
  const Eigen::MatrixXd scaled = x.array().rowwise() * lengths.cwiseInverse().transpose().array();
  return scaled * z_;
}

Eigen::MatrixXd RandomFourierFeatures::FromProjection(const Eigen::MatrixXd& projection,
                                                      double inverse_scale) const {
  Eigen::MatrixXd phase = inverse_scale * projection;
  phase.rowwise() += b_;
  return std::sqrt(2.0 / static_cast<double>(feature_count())) * phase.array().cos().matrix();
}

Eigen::MatrixXd RandomFourierFeatures::Map(const Eigen::MatrixXd& x,
                                           const Eigen::VectorXd& lengths) const {
  return FromProjection(Project(x, lengths), 1.0);
}

BayesianLinearFit FitTemperedRegression(const Eigen::MatrixXd& phi, const Eigen::MatrixXd& actions,
                                        const Eigen::VectorXd& weights, double prior_std,
                                        double noise_std, const CensoredSides* censored,
                                        const Eigen::VectorXd& action_limit,
                                        const RffPolicyOptions& options) {
  const Censoring censoring = MakeCensoring(censored, action_limit, options);
  const Posterior posterior =
      FactorPosterior(phi, actions, weights, prior_std, noise_std, censoring);
  if (!posterior.ok) {
    throw NumericalError("learn.policy",
                         "posterior precision of the policy regression is not "
                         "positive definite (sigma_p = " +
                             std::to_string(prior_std) +
                             ", sigma_n = " + std::to_string(noise_std) + ")");
  }
  const Eigen::Index f = phi.cols();
  BayesianLinearFit fit;
  fit.prior_std = prior_std;
  fit.noise_std = noise_std;
  fit.mean = posterior.mean;
  fit.covariance = posterior.factor.solve(Eigen::MatrixXd::Identity(f, f));
  fit.targets = posterior.targets;
  fit.censored_iterations = posterior.iterations;
  return fit;
}

BayesianLinearFit FitTemperedRegression(const Eigen::MatrixXd& phi, const Eigen::MatrixXd& actions,
                                        const Eigen::VectorXd& weights, double prior_std,
                                        double noise_std) {
  return FitTemperedRegression(phi, actions, weights, prior_std, noise_std, nullptr, {}, {});
}

Eigen::MatrixXd PredictiveMean(const BayesianLinearFit& fit, const Eigen::MatrixXd& phi) {
  return phi * fit.mean;
}

Eigen::VectorXd PredictiveVariance(const BayesianLinearFit& fit, const Eigen::MatrixXd& phi) {
  const Eigen::MatrixXd projected = phi * fit.covariance;
  return (projected.cwiseProduct(phi).rowwise().sum().array() + fit.noise_std * fit.noise_std)
      .matrix();
}

double TemperedLogEvidence(const Eigen::MatrixXd& phi, const Eigen::MatrixXd& actions,
                           const Eigen::VectorXd& weights, double prior_std, double noise_std) {
  // Woodbury with Lambda = W / sn^2 on the samples with w > 0:
  // C^{-1} = Lambda - Lambda Phi A^{-1} Phi^T Lambda, log|C| = sum log(sn^2/w) + log|A| + F log
  // sp^2.
  const double noise_var = noise_std * noise_std, prior_var = prior_std * prior_std;
  const Eigen::Index f = phi.cols();
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(f, f) / prior_var;
  Eigen::VectorXd projected = Eigen::VectorXd::Zero(f);
  double log_det = static_cast<double>(f) * std::log(prior_var), quad = 0.0, extra = 0.0;
  Eigen::MatrixXd phi_t_lambda_a = Eigen::MatrixXd::Zero(f, actions.cols());
  Eigen::Index used = 0;
  for (Eigen::Index i = 0; i < phi.rows(); ++i) {
    const double w = weights[i];
    if (w <= 0.0) continue;
    ++used;
    const double lambda = w / noise_var;
    a.selfadjointView<Eigen::Lower>().rankUpdate(phi.row(i).transpose(), lambda);
    phi_t_lambda_a.noalias() += lambda * phi.row(i).transpose() * actions.row(i);
    quad += lambda * actions.row(i).squaredNorm();
    log_det += std::log(noise_var / w);
    extra += 0.5 * (1.0 - w) * std::log(2.0 * std::numbers::pi * noise_var) - 0.5 * std::log(w);
  }
  a.triangularView<Eigen::StrictlyUpper>() = a.transpose();
  const Eigen::LLT<Eigen::MatrixXd> llt(a);
  if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
  log_det += 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  const Eigen::MatrixXd solved = llt.solve(phi_t_lambda_a);
  quad -= (phi_t_lambda_a.cwiseProduct(solved)).sum();
  const double k = static_cast<double>(actions.cols());
  return -0.5 * quad - 0.5 * k * log_det - 0.5 * k * static_cast<double>(used) * kLogTwoPi +
         k * extra;
}

Eigen::MatrixXd ClipActions(const Eigen::MatrixXd& actions, const Eigen::VectorXd& limit) {
  Eigen::MatrixXd out = actions;
  for (Eigen::Index k = 0; k < out.cols(); ++k) {
    out.col(k) = out.col(k).cwiseMax(-limit[k]).cwiseMin(limit[k]);
  }
  return out;
}

RffPolicy::RffPolicy(RandomFourierFeatures features, Eigen::VectorXd lengths, BayesianLinearFit fit,
                     Eigen::VectorXd action_limit, bool bound_mean)
    : features_(std::move(features)),
      lengths_(std::move(lengths)),
      fit_(std::move(fit)),
      action_limit_(std::move(action_limit)),
      bound_mean_(bound_mean) {}

Eigen::MatrixXd RffPolicy::Features(const Eigen::MatrixXd& features) const {
  return features_.Map(features, lengths_);
}

Eigen::MatrixXd RffPolicy::MeanOf(const Eigen::MatrixXd& phi) const {
  const Eigen::MatrixXd mean = PredictiveMean(fit_, phi);
  return bound_mean_ ? ClipActions(mean, action_limit_) : mean;
}

Eigen::MatrixXd RffPolicy::Mean(const Eigen::MatrixXd& features) const {
  return MeanOf(Features(features));
}

Eigen::VectorXd RffPolicy::Variance(const Eigen::MatrixXd& features) const {
  return PredictiveVariance(fit_, Features(features));
}

Eigen::MatrixXd RffPolicy::Act(const Eigen::MatrixXd& features, std::span<Rng> rngs,
                               bool explore) const {
  CheckPolicyRows(features, features_.input_size(), rngs, explore);
  const Eigen::MatrixXd phi = Features(features);
  const Eigen::MatrixXd mean = MeanOf(phi);
  if (!explore) return mean;
  const Eigen::VectorXd row_std = PredictiveVariance(fit_, phi).array().sqrt().matrix();
  return DrawGaussian(mean, row_std, Eigen::VectorXd::Ones(mean.cols()), rngs);
}

bool RffPolicy::Distribution(const Eigen::MatrixXd& features, Eigen::MatrixXd* mean,
                             Eigen::MatrixXd* std) const {
  CheckPolicyRows(features, features_.input_size(), {}, false);
  const Eigen::MatrixXd phi = Features(features);
  *mean = MeanOf(phi);
  *std = PredictiveVariance(fit_, phi).array().sqrt().matrix().replicate(1, mean->cols());
  return true;
}

Eigen::MatrixXd RffPolicy::ActClipped(const Eigen::MatrixXd& features, std::span<Rng> rngs,
                                      bool explore) const {
  return ClipActions(Act(features, rngs, explore), action_limit_);
}

GaussianInitialPolicy::GaussianInitialPolicy(Eigen::VectorXd action_limit, double std_fraction)
    : action_limit_(std::move(action_limit)), std_(std_fraction * action_limit_) {}

Eigen::MatrixXd GaussianInitialPolicy::Act(const Eigen::MatrixXd& features, std::span<Rng> rngs,
                                           bool explore) const {
  if (explore && static_cast<Eigen::Index>(rngs.size()) < features.rows()) {
    throw std::invalid_argument("learn.policy: " + std::to_string(rngs.size()) + " rngs for " +
                                std::to_string(features.rows()) + " rows");
  }
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(features.rows(), std_.size());
  if (!explore) return zero;
  return DrawGaussian(zero, Eigen::VectorXd::Ones(features.rows()), std_, rngs);
}

bool GaussianInitialPolicy::Distribution(const Eigen::MatrixXd& features, Eigen::MatrixXd* mean,
                                         Eigen::MatrixXd* std) const {
  *mean = Eigen::MatrixXd::Zero(features.rows(), std_.size());
  *std = std_.transpose().replicate(features.rows(), 1);
  return true;
}

Eigen::MatrixXd GaussianInitialPolicy::ActClipped(const Eigen::MatrixXd& features,
                                                  std::span<Rng> rngs, bool explore) const {
  return ClipActions(Act(features, rngs, explore), action_limit_);
}

RffPolicyFit FitRffPolicy(const Eigen::MatrixXd& x, const Eigen::MatrixXd& actions,
                          const Eigen::VectorXd& weights, const Rollouts& rollouts,
                          const Eigen::VectorXd& base_lengths, const Eigen::VectorXd& action_limit,
                          const RffPolicyOptions& options, uint64_t seed,
                          const CensoredSides* censored) {
  if (censored != nullptr &&
      (censored->rows() != actions.rows() || censored->cols() != actions.cols())) {
    throw std::invalid_argument("learn.policy: censoring sides do not match the actions");
  }
  if (censored != nullptr && options.method == PolicyFitMethod::kEvidence) {
    throw std::invalid_argument(
        "learn.policy: the evidence of a censored regression has no closed form; use the "
        "held-out fit");
  }
  const Censoring censoring = MakeCensoring(censored, action_limit, options);
  RandomFourierFeatures rff(static_cast<int>(x.cols()), options.feature_count, seed);
  const Eigen::MatrixXd projection = rff.Project(x, base_lengths);
  const double floor = options.noise_floor_fraction * action_limit.minCoeff();
  const Eigen::RowVectorXd mean_a = actions.colwise().mean();
  const double spread =
      std::sqrt((actions.rowwise() - mean_a).squaredNorm() /
                static_cast<double>(std::max<Eigen::Index>(actions.size() - 1, 1)));
  const double std_a = std::max(spread, std::max(floor, 1e-12));
  if (!(options.prior_std_max > 0.0)) {
    throw std::invalid_argument("learn.policy: prior_std_max must be > 0");
  }
  const PolicyParameterBox box{
      floor,
      options.prior_std_max,
      {0.0, std::log(std::min(std_a, options.prior_std_max)), std::log(0.5 * std_a)}};
  std::array<std::vector<int>, 2> folds;
  if (options.method == PolicyFitMethod::kHeldOut) {
    if (rollouts.count() < 2) {
      throw std::invalid_argument("learn.policy: held-out fit needs >= 2 roll-outs");
    }
    for (int r = 0; r < rollouts.count(); ++r) {
      for (int i = rollouts.first(r); i <= rollouts.last(r); ++i) folds[r % 2].push_back(i);
    }
  }
  auto objective = [&](const Eigen::VectorXd& theta) {
    const std::array<double, 3> h = box.Decode(theta);
    if (options.method == PolicyFitMethod::kEvidence) {
      return -TemperedLogEvidence(rff.FromProjection(projection, 1.0 / h[0]), actions, weights,
                                  h[1], h[2]);
    }
    return -HeldOutLogDensity(rff, projection, actions, weights, folds, h, censoring);
  };
  if (options.start.size() != 0 && options.start.size() != 3) {
    throw std::invalid_argument("learn.policy: a start of " +
                                std::to_string(options.start.size()) +
                                " parameters for a search of 3");
  }
  NelderMeadOptions nm;
  nm.max_evaluations = options.max_evaluations;
  nm.initial_step = options.initial_step;
  nm.value_tolerance = options.value_tolerance;
  nm.point_tolerance = options.point_tolerance;
  const Eigen::VectorXd centre = Eigen::Map<const Eigen::Vector3d>(box.centre.data());
  const Eigen::VectorXd start = options.start.size() == 0 ? centre : options.start;
  const NelderMeadResult best = MinimiseNelderMead(objective, start, nm);
  const std::array<double, 3> h = box.Decode(best.point);

  RffPolicyFit out;
  out.hyper.length_multiplier = h[0];
  out.hyper.lengths = base_lengths * h[0];
  out.hyper.prior_std = h[1];
  out.hyper.noise_std = h[2];
  out.hyper.objective = -best.value;
  out.hyper.evaluations = best.evaluations;
  // The decoded values, not best.point: a point past the box or below the noise floor would
  // start the next search where the objective is flat along that coordinate.
  out.hyper.theta = Eigen::Vector3d(std::log(h[0]), std::log(h[1]), std::log(h[2]));
  BayesianLinearFit fit = FitTemperedRegression(rff.FromProjection(projection, 1.0 / h[0]), actions,
                                                weights, h[1], h[2], censored, action_limit,
                                                options);
  out.targets = fit.targets;
  out.censored_iterations = fit.censored_iterations;
  out.policy = std::make_unique<RffPolicy>(std::move(rff), out.hyper.lengths, std::move(fit),
                                           action_limit,
                                           options.mean_range == PolicyMeanRange::kBounded);
  return out;
}

}  // namespace srl::runtime::learn
