#include "runtime/learn/censored_regression.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace srl::runtime::learn {
namespace {

constexpr double kHalfLogTwoPi = 0.91893853320467274;  // log(2 pi) / 2
// Beyond this z, 1 - Phi(z) < 1e-15 loses relative precision through erfc's cancellation-free
// but underflow-prone form; the continued fraction below is accurate to 1e-16 there.
constexpr double kTailStart = 8.0;

// Mills ratio R(z) = (1 - Phi(z)) / phi(z) for z >= kTailStart by Laplace's continued fraction
// R = 1 / (z + 1 / (z + 2 / (z + 3 / (z + ...)))), evaluated from the back.
double MillsRatioTail(double z) {
  double tail = z;
  for (int k = 40; k >= 1; --k) tail = z + k / tail;
  return 1.0 / tail;
}

// Where the limit on `side` lies in units of the Gaussian N(mean, sd^2), counted outwards:
// the censored entry's likelihood is 1 - Phi of it.
double TailPoint(double limit, int side, double mean, double sd) {
  return (limit - side * mean) / sd;
}

// E[a | a beyond side * limit] for a ~ N(mean, sd^2), with z = TailPoint(...).
double TruncatedMean(double mean, int side, double sd, double z) {
  return mean + side * sd * InverseMillsRatio(z);
}

}  // namespace

CensoredSides CensoredSidesOf(const Eigen::MatrixXd& actions, const Eigen::VectorXd& limit) {
  if (limit.size() != actions.cols()) {
    throw std::invalid_argument("learn.policy: an action limit of size " +
                                std::to_string(limit.size()) + " for actions of width " +
                                std::to_string(actions.cols()));
  }
  CensoredSides sides = CensoredSides::Zero(actions.rows(), actions.cols());
  for (Eigen::Index k = 0; k < actions.cols(); ++k) {
    for (Eigen::Index i = 0; i < actions.rows(); ++i) {
      if (actions(i, k) >= limit[k]) sides(i, k) = 1;
      if (actions(i, k) <= -limit[k]) sides(i, k) = -1;
    }
  }
  return sides;
}

double InverseMillsRatio(double z) {
  if (z >= kTailStart) return 1.0 / MillsRatioTail(z);
  const double density = std::exp(-0.5 * z * z - kHalfLogTwoPi);
  return density / (0.5 * std::erfc(z / std::numbers::sqrt2));
}

double LogNormalSurvival(double z) {
  if (z >= kTailStart) return -0.5 * z * z - kHalfLogTwoPi + std::log(MillsRatioTail(z));
  return std::log(0.5 * std::erfc(z / std::numbers::sqrt2));
}

double CensoredLogLikelihood(double action, int side, double limit, double mean, double variance) {
  if (side == 0) {
    const double r = action - mean;
    return -kHalfLogTwoPi - 0.5 * std::log(variance) - 0.5 * r * r / variance;
  }
  return LogNormalSurvival(TailPoint(limit, side, mean, std::sqrt(variance)));
}

Eigen::MatrixXd CompleteCensoredTargets(const Eigen::MatrixXd& mean,
                                        const Eigen::MatrixXd& actions,
                                        const CensoredSides& sides, const Eigen::VectorXd& limit,
                                        double noise_std) {
  Eigen::MatrixXd targets = actions;
  for (Eigen::Index k = 0; k < actions.cols(); ++k) {
    for (Eigen::Index i = 0; i < actions.rows(); ++i) {
      const int side = sides(i, k);
      if (side == 0) continue;
      const double z = TailPoint(limit[k], side, mean(i, k), noise_std);
      targets(i, k) = TruncatedMean(mean(i, k), side, noise_std, z);
    }
  }
  return targets;
}

double CensoredCurvature(double z) {
  const double lambda = InverseMillsRatio(z);
  return std::clamp(lambda * (lambda - z), 0.0, 1.0);
}

namespace {

// One action column of the censored regression: log posterior, gradient and curvatures at the
// fitted means m = Phi beta.
struct ColumnState {
  double log_posterior = 0.0;
  Eigen::VectorXd residual;   // w (t - m) / sn^2, t the E-step targets
  Eigen::VectorXd curvature;  // w c / sn^2, c = 1 observed, CensoredCurvature censored
};

double ColumnLogPosterior(const Eigen::VectorXd& m, const Eigen::VectorXd& beta,
                          const Eigen::MatrixXd& actions, const CensoredSides& sides,
                          const Eigen::VectorXd& weights, Eigen::Index column, double limit,
                          double prior_var, double noise_var) {
  double total = -0.5 * beta.squaredNorm() / prior_var;
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    if (weights[i] == 0.0) continue;
    total += weights[i] * CensoredLogLikelihood(actions(i, column), sides(i, column), limit, m[i],
                                                noise_var);
  }
  return total;
}

ColumnState EvaluateColumn(const Eigen::VectorXd& m, const Eigen::VectorXd& beta,
                           const Eigen::MatrixXd& actions, const CensoredSides& sides,
                           const Eigen::VectorXd& weights, Eigen::Index column, double limit,
                           double prior_var, double noise_std) {
  const double noise_var = noise_std * noise_std;
  ColumnState out;
  out.log_posterior = ColumnLogPosterior(m, beta, actions, sides, weights, column, limit,
                                         prior_var, noise_var);
  out.residual.resize(m.size());
  out.curvature.resize(m.size());
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    const int side = sides(i, column);
    double target = actions(i, column), c = 1.0;
    if (side != 0) {
      const double z = TailPoint(limit, side, m[i], noise_std);
      target = TruncatedMean(m[i], side, noise_std, z);
      c = CensoredCurvature(z);
    }
    out.residual[i] = weights[i] * (target - m[i]) / noise_var;
    out.curvature[i] = weights[i] * c / noise_var;
  }
  return out;
}

}  // namespace

CensoredMap CensoredRegressionMap(const Eigen::MatrixXd& phi, const Eigen::MatrixXd& actions,
                                  const Eigen::VectorXd& weights, const CensoredSides& sides,
                                  const Eigen::VectorXd& limit, double prior_std,
                                  double noise_std, const Eigen::LLT<Eigen::MatrixXd>& precision,
                                  const Eigen::MatrixXd& start, const CensoredMapOptions& options) {
  const double prior_var = prior_std * prior_std;
  CensoredMap out;
  out.mean = start;
  for (Eigen::Index k = 0; k < actions.cols(); ++k) {
    Eigen::VectorXd beta = start.col(k);
    Eigen::VectorXd m = phi * beta;
    bool converged = false;
    int iterations = 0;
    while (!converged && iterations < options.max_newton) {
      ++iterations;
      const ColumnState now =
          EvaluateColumn(m, beta, actions, sides, weights, k, limit[k], prior_var, noise_std);
      const Eigen::VectorXd gradient = phi.transpose() * now.residual - beta / prior_var;
      // Newton step H delta = gradient, H v = Phi^T (curvature .* Phi v) + v / sp^2, by CG
      // preconditioned with A (H <= A: the censored entries only lower the curvature).
      Eigen::VectorXd delta = Eigen::VectorXd::Zero(beta.size());
      Eigen::VectorXd r = gradient, z = precision.solve(r), p = z;
      double rz = r.dot(z);
      const double stop = 1e-3 * std::sqrt(std::max(rz, 0.0));
      for (int cg = 0; cg < options.max_cg && std::sqrt(std::max(rz, 0.0)) > stop; ++cg) {
        const Eigen::VectorXd hp =
            phi.transpose() * (now.curvature.array() * (phi * p).array()).matrix() +
            p / prior_var;
        const double curvature = p.dot(hp);
        if (!(curvature > 0.0)) break;
        const double step = rz / curvature;
        delta += step * p;
        r -= step * hp;
        z = precision.solve(r);
        const double rz_next = r.dot(z);
        p = z + (rz_next / rz) * p;
        rz = rz_next;
      }
      // Backtracking on the concave log posterior (Armijo).
      const Eigen::VectorXd m_step = phi * delta;
      const double slope = gradient.dot(delta);
      double scale = 1.0;
      for (int halving = 0; halving < 40; ++halving, scale *= 0.5) {
        const double value =
            ColumnLogPosterior(m + scale * m_step, beta + scale * delta, actions, sides, weights,
                               k, limit[k], prior_var, noise_std * noise_std);
        if (value >= now.log_posterior + 1e-4 * scale * slope) break;
      }
      beta += scale * delta;
      m += scale * m_step;
      converged = !(scale * m_step.lpNorm<Eigen::Infinity>() > options.tolerance);
    }
    out.mean.col(k) = beta;
    out.newton_iterations = std::max(out.newton_iterations, iterations);
  }
  out.targets = CompleteCensoredTargets(phi * out.mean, actions, sides, limit, noise_std);
  return out;
}

}  // namespace srl::runtime::learn
