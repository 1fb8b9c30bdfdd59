#include "runtime/learn/embedding.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "runtime/core/errors.h"
#include "runtime/learn/kernels.h"

namespace srl::runtime::learn {

Rollouts SplitRollouts(const std::vector<int>& rollout_id) {
  if (rollout_id.empty()) throw std::invalid_argument("learn: no transitions");
  Rollouts out;
  std::vector<int> seen;
  for (int i = 0; i < static_cast<int>(rollout_id.size()); ++i) {
    if (i == 0 || rollout_id[i] != rollout_id[i - 1]) {
      for (int id : seen) {
        if (id == rollout_id[i]) {
          throw std::invalid_argument("learn: transitions of roll-out " + std::to_string(id) +
                                      " are not contiguous (again at transition " +
                                      std::to_string(i) + ")");
        }
      }
      seen.push_back(rollout_id[i]);
      out.begin.push_back(i);
    }
  }
  out.begin.push_back(static_cast<int>(rollout_id.size()));
  return out;
}

Eigen::MatrixXd RepresenterStates(const Eigen::MatrixXd& x, const Eigen::MatrixXd& x_next,
                                  const Rollouts& rollouts, RepresenterSet set) {
  if (set == RepresenterSet::kStates) return x;
  Eigen::MatrixXd out(x.rows() + rollouts.count(), x.cols());
  out.topRows(x.rows()) = x;
  for (int r = 0; r < rollouts.count(); ++r) out.row(x.rows() + r) = x_next.row(rollouts.last(r));
  return out;
}

BellmanBlocks ComputeBellmanBlocks(const Eigen::MatrixXd& x, const Eigen::MatrixXd& x_next,
                                   const Rollouts& rollouts, const Eigen::MatrixXd& representers,
                                   const Eigen::VectorXd& state_lengths) {
  BellmanBlocks blocks;
  blocks.kcur = GaussianKernel(x, representers, state_lengths);
  blocks.knext = GaussianKernel(x_next, representers, state_lengths);
  // The first transition of each roll-out starts at its initial state, so k0 averages rows of
  // Kcur (no extra kernel evaluations).
  blocks.k0 = Eigen::VectorXd::Zero(representers.rows());
  for (int r = 0; r < rollouts.count(); ++r) {
    blocks.k0 += blocks.kcur.row(rollouts.first(r)).transpose();
  }
  blocks.k0 /= static_cast<double>(rollouts.count());
  return blocks;
}

TransitionEmbedding::TransitionEmbedding(const Eigen::MatrixXd& x, const Eigen::MatrixXd& actions,
                                         const EmbeddingParameters& parameters)
    : lambda_(parameters.lambda) {
  Eigen::MatrixXd k = StateActionKernel(x, actions, x, actions, parameters.state_lengths,
                                        parameters.action_lengths);
  const Eigen::Index n = k.rows();
  k.diagonal().array() += lambda_;
  const double max_diagonal = k.diagonal().maxCoeff();
  factor_.compute(k);
  bool ok = factor_.info() == Eigen::Success;
  if (ok) {
    // Eigen's LLT only rejects non-positive pivots; a pivot at rounding level means the
    // solve would amplify noise by 1/eps, so treat it as singular too.
    const Eigen::VectorXd pivots = factor_.matrixLLT().diagonal().array().square();
    const double threshold =
        static_cast<double>(n) * std::numeric_limits<double>::epsilon() * max_diagonal;
    ok = pivots.allFinite() && pivots.minCoeff() > threshold;
  }
  if (!ok) {
    std::ostringstream message;
    message << "Cholesky of Ksa + lambda I failed (matrix not numerically positive definite) "
            << "with lambda = " << lambda_ << ", n = " << n;
    throw NumericalError("learn.embedding", message.str());
  }
}

Eigen::MatrixXd TransitionEmbedding::Apply(const Eigen::MatrixXd& m) const {
  Eigen::MatrixXd out = factor_.solve(m);
  out *= -lambda_;
  out += m;
  return out;
}

Eigen::MatrixXd TransitionEmbedding::Matrix() const {
  return Apply(Eigen::MatrixXd::Identity(size(), size()));
}

Eigen::MatrixXd BellmanErrorMatrix(const TransitionEmbedding& embedding,
                                   const BellmanBlocks& blocks, double gamma) {
  Eigen::MatrixXd d = embedding.Apply(blocks.knext);
  d *= gamma;
  d.rowwise() += (1.0 - gamma) * blocks.k0.transpose();
  d -= blocks.kcur;
  return d;
}

}  // namespace srl::runtime::learn
