// Conditional embedding of the transitions and the Bellman-error matrix of NP-REPS
// (docs/algorithms.md 2.4-2.6): B = Ksa (Ksa + lambda I)^{-1},
// D = gamma B Knext + (1-gamma) 1 k0^T - Kcur.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <vector>

#include "runtime/core/enum_names.h"

namespace srl::runtime::learn {

/// Roll-out boundaries of a window whose transitions are contiguous per roll-out.
struct Rollouts {
  /// begin[r] = first transition of roll-out r; begin.back() = n (sentinel).
  std::vector<int> begin;

  int count() const { return static_cast<int>(begin.size()) - 1; }
  int first(int r) const { return begin[r]; }
  int last(int r) const { return begin[r + 1] - 1; }
};

/// Splits by changes of `rollout_id`. @throws std::invalid_argument if an id reappears after
/// another roll-out (transitions of one roll-out must be contiguous) or the list is empty.
Rollouts SplitRollouts(const std::vector<int>& rollout_id);

/// Which states carry a value-function representer (docs/algorithms.md 2.4).
enum class RepresenterSet {
  kAll,     ///< every x_i and the last x' of each roll-out: m = n + R (exact)
  kStates,  ///< every x_i only: m = n (cheaper)
};
constexpr std::array<Spelling<RepresenterSet>, 2> Spellings(RepresenterSet) {
  return {{{RepresenterSet::kAll, "all"}, {RepresenterSet::kStates, "states"}}};
}

/// The representer states, m x d: x, then (kAll) the last x' of each roll-out in order.
Eigen::MatrixXd RepresenterStates(const Eigen::MatrixXd& x, const Eigen::MatrixXd& x_next,
                                  const Rollouts& rollouts, RepresenterSet set);

/// k_s blocks of docs/algorithms.md 2.6: Kcur (n x m), Knext (n x m), k0 (m, mean over roll-outs of
/// k_s(x_0^(r), xt_j)).
struct BellmanBlocks {
  Eigen::MatrixXd kcur;
  Eigen::MatrixXd knext;
  Eigen::VectorXd k0;
};

BellmanBlocks ComputeBellmanBlocks(const Eigen::MatrixXd& x, const Eigen::MatrixXd& x_next,
                                   const Rollouts& rollouts, const Eigen::MatrixXd& representers,
                                   const Eigen::VectorXd& state_lengths);

/// Bandwidths of the state-action kernel k_sa (per dimension) and the regulariser.
struct EmbeddingParameters {
  Eigen::VectorXd state_lengths;
  Eigen::VectorXd action_lengths;
  double lambda = 1e-2;
};

/// B = Ksa (Ksa + lambda I)^{-1} = I - lambda (Ksa + lambda I)^{-1}, held as one Cholesky.
class TransitionEmbedding {
 public:
  /// @throws NumericalError("learn.embedding") when Ksa + lambda I is not numerically positive
  /// definite (message names lambda and n).
  TransitionEmbedding(const Eigen::MatrixXd& x, const Eigen::MatrixXd& actions,
                      const EmbeddingParameters& parameters);

  int size() const { return static_cast<int>(factor_.rows()); }
  double lambda() const { return lambda_; }
  /// B M for an n-row matrix M: M - lambda (Ksa + lambda I)^{-1} M.
  Eigen::MatrixXd Apply(const Eigen::MatrixXd& m) const;
  /// B itself (n x n; symmetric).
  Eigen::MatrixXd Matrix() const;

 private:
  Eigen::LLT<Eigen::MatrixXd> factor_;
  double lambda_;
};

/// D = gamma B Knext + (1 - gamma) 1 k0^T - Kcur  (n x m).
Eigen::MatrixXd BellmanErrorMatrix(const TransitionEmbedding& embedding,
                                   const BellmanBlocks& blocks, double gamma);

}  // namespace srl::runtime::learn
