// The censored (Tobit) likelihood of actions executed at the action limit (docs/algorithms.md
// 4.5): a draw of N(m, s^2) that the world clips is known only to lie at or beyond the limit,
// so its likelihood is the Gaussian's tail mass there, not a density at the drawn value.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace srl::runtime::learn {

/// Per sample and action dimension: +1 executed at +limit, -1 at -limit, 0 inside the limits
/// (observed exactly).
using CensoredSides = Eigen::Array<signed char, Eigen::Dynamic, Eigen::Dynamic>;

/// The sides of clipped actions: an entry at or beyond +-limit_k is censored on that side.
/// @throws std::invalid_argument when limit has a size other than actions.cols().
CensoredSides CensoredSidesOf(const Eigen::MatrixXd& actions, const Eigen::VectorXd& limit);

/// phi(z) / (1 - Phi(z)), the inverse Mills ratio, to full precision for every finite z
/// (a continued fraction where 1 - Phi(z) underflows).
double InverseMillsRatio(double z);

/// log(1 - Phi(z)), to full precision for every finite z.
double LogNormalSurvival(double z);

/// Log-likelihood of one observed action under N(mean, variance): the density of `action` with
/// side 0, otherwise the mass at or beyond side * limit (action is then ignored).
double CensoredLogLikelihood(double action, int side, double limit, double mean, double variance);

/// E-step of the censored regression: targets(i, k) = actions(i, k) where sides(i, k) = 0,
/// otherwise E[a | a beyond side * limit_k] for a ~ N(mean(i, k), noise_std^2),
/// = mean + side * noise_std * InverseMillsRatio((limit_k - side * mean) / noise_std).
Eigen::MatrixXd CompleteCensoredTargets(const Eigen::MatrixXd& mean,
                                        const Eigen::MatrixXd& actions,
                                        const CensoredSides& sides, const Eigen::VectorXd& limit,
                                        double noise_std);

/// Curvature factor of a censored entry: -d^2/dm^2 log(1 - Phi((limit - side m) / s)) * s^2 =
/// lambda (lambda - z) in (0, 1), z = (limit - side m) / s, lambda = InverseMillsRatio(z).
double CensoredCurvature(double z);

struct CensoredMapOptions {
  int max_newton = 30;
  int max_cg = 40;
  /// Stop when a Newton step moves no fitted mean by more than this (action units).
  double tolerance = 1e-6;
};

struct CensoredMap {
  Eigen::MatrixXd mean;     ///< F x k weights beta at the optimum
  Eigen::MatrixXd targets;  ///< n x k: the actions, censored ones as E-step means at beta
  int newton_iterations = 0;  ///< the most any column took (options.max_newton: stopped short)
};

/// The MAP of the censored (Tobit) regression a_ik ~ N(phi_i^T beta_k, sn^2), beta_k ~
/// N(0, sp^2 I), with the tempered likelihood (entry i weighted by w_i): per action column,
/// Newton steps from `start`, each solved by conjugate gradients preconditioned with
/// `precision` = the Cholesky of A = Phi^T W Phi / sn^2 + I / sp^2 (the Hessian with every
/// entry observed; the censored Hessian replaces w_i by w_i CensoredCurvature), with a
/// backtracking line search on the log posterior, which is concave.
CensoredMap CensoredRegressionMap(const Eigen::MatrixXd& phi, const Eigen::MatrixXd& actions,
                                  const Eigen::VectorXd& weights, const CensoredSides& sides,
                                  const Eigen::VectorXd& limit, double prior_std,
                                  double noise_std, const Eigen::LLT<Eigen::MatrixXd>& precision,
                                  const Eigen::MatrixXd& start, const CensoredMapOptions& options);

}  // namespace srl::runtime::learn
