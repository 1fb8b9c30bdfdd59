#include "runtime/learn/policy_step.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "runtime/core/errors.h"

namespace srl::runtime::learn {

Eigen::VectorXd GaussianKl(const Eigen::MatrixXd& m1, const Eigen::MatrixXd& s1,
                           const Eigen::MatrixXd& m0, const Eigen::MatrixXd& s0) {
  const Eigen::ArrayXXd ratio = (s1.array() / s0.array()).square();
  const Eigen::ArrayXXd shift = ((m1 - m0).array() / s0.array()).square();
  return (0.5 * (ratio + shift - 1.0 - ratio.log())).rowwise().sum().matrix();
}

double MeanKlFrom(const Policy& policy, const PolicyAnchor& anchor) {
  Eigen::MatrixXd mean, spread;
  if (anchor.empty() || !policy.Distribution(anchor.x, &mean, &spread)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return GaussianKl(mean, spread, anchor.mean, anchor.std).mean();
}

AnchoredData AnchorRows(const Eigen::MatrixXd& x, const Eigen::MatrixXd& targets,
                        const Eigen::VectorXd& weights, const CensoredSides* censored,
                        const PolicyAnchor& anchor, double multiplier) {
  const Eigen::Index n = x.rows(), p = anchor.x.rows();
  AnchoredData out;
  out.x.resize(n + p, x.cols());
  out.x << x, anchor.x;
  out.targets.resize(n + p, targets.cols());
  out.targets << targets, anchor.mean;
  // Row j's weight is proportional to q_j, the mean over k of 1 / s_jk^2, so that the rows'
  // weighted squared errors are a multiple of the mean part of the mean KL (exactly when the
  // previous std is the same in every dimension, as for every Gaussian policy here but the
  // initial one); all of them together weigh nu times the samples.
  const Eigen::VectorXd precision = anchor.std.array().square().inverse().rowwise().mean();
  out.weights.resize(n + p);
  out.weights << weights, (multiplier * weights.sum() / precision.sum()) * precision;
  if (censored != nullptr) {
    out.sides = CensoredSides::Zero(n + p, targets.cols());
    out.sides.topRows(n) = *censored;
  }
  return out;
}

namespace {

struct Trial {
  std::unique_ptr<RffPolicy> policy;
  double kl = 0.0;
  AnchoredData data;
};

}  // namespace

BoundedPolicy BoundPolicyStep(std::unique_ptr<RffPolicy> fitted, const Eigen::MatrixXd& x,
                              const Eigen::MatrixXd& targets, const Eigen::VectorXd& weights,
                              const CensoredSides* censored, const Eigen::VectorXd& action_limit,
                              const PolicyAnchor& anchor, const RffPolicyOptions& fit_options,
                              const PolicyStepOptions& options) {
  if (!anchor.empty() && (anchor.x.cols() != x.cols() || anchor.mean.rows() != anchor.x.rows() ||
                          anchor.std.rows() != anchor.x.rows() ||
                          anchor.mean.cols() != targets.cols() ||
                          anchor.std.cols() != targets.cols())) {
    throw std::invalid_argument("learn.policy: the previous policy's states and distribution "
                                "do not match the window");
  }
  BoundedPolicy out;
  out.outcome.free_kl = MeanKlFrom(*fitted, anchor);
  out.outcome.kl = out.outcome.free_kl;
  out.data.x = x;
  out.data.targets = fitted->fit().targets;
  out.data.weights = weights;
  if (censored != nullptr) out.data.sides = *censored;
  out.policy = std::move(fitted);
  if (!(out.outcome.free_kl > options.bound)) return out;  // it holds, or there is no anchor

  const RffPolicy& free = *out.policy;
  const BayesianLinearFit& free_fit = free.fit();
  auto fit_at = [&](double log_multiplier) {
    Trial trial;
    trial.data = AnchorRows(x, targets, weights, censored, anchor, std::exp(log_multiplier));
    BayesianLinearFit fit = FitTemperedRegression(
        free.features().Map(trial.data.x, free.lengths()), trial.data.targets, trial.data.weights,
        free_fit.prior_std, free_fit.noise_std, censored != nullptr ? &trial.data.sides : nullptr,
        action_limit, fit_options);
    trial.data.targets = fit.targets;
    trial.policy = std::make_unique<RffPolicy>(free.features(), free.lengths(), std::move(fit),
                                               action_limit, free.bound_mean());
    trial.kl = MeanKlFrom(*trial.policy, anchor);
    if (!std::isfinite(trial.kl)) {
      throw NumericalError("learn.policy", "the bounded policy fit's KL is not finite");
    }
    ++out.outcome.fits;
    return trial;
  };
  // g(u) = log KL - log bound at u = log nu: positive at the free end, falls as nu grows.
  const double target = std::log(options.bound);
  double lo = std::log(options.min_multiplier), g_lo = std::log(out.outcome.free_kl) - target;
  double hi = 0.0;  // anchors as heavy as the samples
  Trial best = fit_at(hi);
  double g_hi = std::log(best.kl) - target;
  const double top = std::log(options.max_multiplier);
  while (g_hi > 0.0 && hi < top && out.outcome.fits < options.max_fits) {
    lo = hi;
    g_lo = g_hi;
    hi = std::min(hi + std::log(100.0), top);
    best = fit_at(hi);
    g_hi = std::log(best.kl) - target;
  }
  if (g_hi > 0.0) {
    out.outcome.reached = false;
  } else {
    // Illinois regula falsi on [lo, hi], g(lo) > 0 >= g(hi); `best` is always the hi end
    // (a policy within the bound). f_lo, f_hi are the secant's values, halved at an end that
    // is kept twice; g_best is the true g at hi.
    const double accept = std::log(1.0 - options.tolerance);
    double f_lo = g_lo, f_hi = g_hi, g_best = g_hi;
    int kept = 0;  // +1: lo was kept by the last step, -1: hi was
    while (g_best < accept && out.outcome.fits < options.max_fits) {
      double u = hi - f_hi * (hi - lo) / (f_hi - f_lo);
      const double margin = 0.01 * (hi - lo);
      if (!(u > lo + margin && u < hi - margin)) u = 0.5 * (lo + hi);
      Trial trial = fit_at(u);
      const double g = std::log(trial.kl) - target;
      if (g > 0.0) {
        lo = u;
        f_lo = g;
        if (kept == -1) f_hi *= 0.5;
        kept = -1;
      } else {
        hi = u;
        f_hi = g_best = g;
        best = std::move(trial);
        if (kept == 1) f_lo *= 0.5;
        kept = 1;
      }
    }
  }
  out.policy = std::move(best.policy);
  out.outcome.kl = best.kl;
  out.outcome.multiplier = std::exp(hi);
  out.data = std::move(best.data);
  return out;
}

}  // namespace srl::runtime::learn
