// Test-only reference solver of the NP-REPS dual (docs/algorithms.md 2.10): alternate a
// bisection on log eta for KL(p) = epsilon with damped Newton steps on alpha; and random test
// problems.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "runtime/core/random.h"
#include "runtime/learn/dual.h"

namespace srl::runtime::learn::testing {

struct ReferenceSolution {
  double eta = 0.0;
  Eigen::VectorXd alpha;
  double value = 0.0;
};

inline double ValueAt(const DualProblem& problem, double eta, const Eigen::VectorXd& alpha) {
  return EvaluateDual(problem, eta, alpha, false).value;
}

// Up to 20 damped Newton steps on alpha with eta fixed; returns the updated alpha.
inline Eigen::VectorXd NewtonOnAlpha(const DualProblem& problem, double eta, Eigen::VectorXd alpha,
                                     double& mu) {
  const Eigen::Index m = alpha.size();
  for (int step = 0; step < 20; ++step) {
    const DualEvaluation at = EvaluateDual(problem, eta, alpha, true);
    const Eigen::VectorXd grad = at.gradient.tail(m);
    if (grad.lpNorm<Eigen::Infinity>() < 1e-13) break;
    const Eigen::MatrixXd h = at.hessian.bottomRightCorner(m, m);
    if (mu < 0.0) mu = 1e-6 * h.trace() / static_cast<double>(m);
    bool accepted = false;
    for (int attempt = 0; attempt < 30 && !accepted; ++attempt) {
      Eigen::MatrixXd damped = h;
      damped.diagonal().array() += mu;
      const Eigen::VectorXd direction = damped.llt().solve(-grad);
      // Armijo backtracking on the step length.
      double t = 1.0;
      for (int k = 0; k < 30; ++k, t *= 0.5) {
        const Eigen::VectorXd trial = alpha + t * direction;
        if (ValueAt(problem, eta, trial) <= at.value + 1e-4 * t * grad.dot(direction)) {
          alpha = trial;
          accepted = true;
          break;
        }
      }
      mu = accepted ? mu * 0.3 : mu * 10.0;
    }
    if (!accepted) break;
  }
  return alpha;
}

inline ReferenceSolution SolveReference(const DualProblem& problem) {
  ReferenceSolution out;
  out.alpha = Eigen::VectorXd::Zero(problem.bellman.cols());
  double mu = -1.0;
  for (int round = 0; round < 50; ++round) {
    const Eigen::VectorXd delta = problem.rewards + problem.bellman * out.alpha;
    out.eta = SolveEtaForKl(delta, problem.epsilon, 1e-8, 1e8);
    out.alpha = NewtonOnAlpha(problem, out.eta, out.alpha, mu);
    const DualEvaluation at = EvaluateDual(problem, out.eta, out.alpha, false);
    if (at.gradient.lpNorm<Eigen::Infinity>() < 1e-12) break;
  }
  out.eta =
      SolveEtaForKl(problem.rewards + problem.bellman * out.alpha, problem.epsilon, 1e-8, 1e8);
  out.value = ValueAt(problem, out.eta, out.alpha);
  return out;
}

// A random dual whose rows d_i surround the origin (n well above m), rewards of scale
// `reward_scale`.
inline DualProblem RandomDual(uint64_t seed, int n, int m, double reward_scale = 1.0) {
  Rng rng(seed);
  DualProblem problem;
  problem.bellman.resize(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) problem.bellman(i, j) = Normal(rng, 0.0, 0.3);
  }
  problem.rewards.resize(n);
  for (int i = 0; i < n; ++i) problem.rewards[i] = reward_scale * Normal(rng, 0.0, 1.0);
  problem.epsilon = 0.5;
  problem.ridge = 1e-6;
  return problem;
}

}  // namespace srl::runtime::learn::testing
