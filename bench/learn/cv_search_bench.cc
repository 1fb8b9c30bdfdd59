// The embedding CV's search both ways (cv_search = nelder_mead | quasi_newton) on the converged
// window of bench/learn/data, with the inputs an update gives it, and one evaluation of its
// objective: the value alone and the value with its gradient.
//
// Cost model per fold (flops, multiply-add = 2), nA training and nT test transitions, E = 300
// evaluation representers, c distance components (state groups + the action):
//   value:    kernels 2 (c + 1) (nA^2 + nA nT) plus nA^2 + nA nT exps, Cholesky nA^3 / 3,
//             solve 2 nA^2 E, product 2 E nA nT
//   gradient: C R^T 2 nA nT E, solve 2 nA^2 E, W (.)^T 2 nA^2 E, W R 2 nA E nT, and the
//             Hadamard sums 4 c (nA^2 + nA nT): 4 E nA (nA + nT) in all, reusing the value's
//             Cholesky (docs/algorithms.md 3.2.1)
// On the converged window (n = 1930, nA = nT = 965, c = 2): value 3.0e8 + 5.6e8 + 5.6e8 = 1.4e9,
// gradient 2.2e9, so a value-and-gradient costs 7.3e9 for both folds, about 2.6 values (2.8e9).
// Quasi-Newton therefore wins when it needs fewer than about 1 / 2.6 of Nelder-Mead's
// evaluations (the triangular solves run below the product's rate, which moves the ratio).
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/core/atomic_file.h"
#include "runtime/core/random.h"
#include "runtime/learn/embedding.h"
#include "runtime/learn/embedding_cv.h"
#include "runtime/learn/kernels.h"
#include "runtime/learn/npreps.h"
#include "runtime/run/window_file.h"

namespace srl::runtime::learn {
namespace {

// The CV's inputs as NpRepsUpdate builds them for the converged window of a real run
// (pendulum_state seed 3, update 20; see npreps_bench.cc), with the run's learner seed.
struct ConvergedCv {
  SampleBatch batch;
  Rollouts rollouts;
  std::vector<int> groups;
  Eigen::VectorXd state_lengths, action_lengths;
  Eigen::MatrixXd representers;
  uint64_t cv_seed = 0;

  ConvergedCv() {
    std::string error;
    const std::string path = SRL_SOURCE_DIR "/bench/learn/data/pendulum_state_converged.csv";
    std::optional<SampleBatch> b = ParseWindowCsv(ReadFile(path), &error);
    if (!b) throw std::runtime_error(path + ": " + error);
    batch = *b;
    const uint64_t learner_seed = DeriveSeed(12773366489153039575ull, "learner");
    const int d = static_cast<int>(batch.x.cols());
    rollouts = SplitRollouts(batch.rollout_id);
    const uint64_t median_seed = DeriveSeed(learner_seed, "median");
    state_lengths = ExpandGroupLengths(
        batch.layout, d, MedianRuleGroupLengths(batch.x, batch.layout, 1.0, median_seed));
    action_lengths = MedianRuleGroupLengths(batch.actions, FeatureLayout{}, 1.0, median_seed);
    representers = RepresenterStates(batch.x, batch.x_next, rollouts, RepresenterSet::kAll);
    groups.assign(static_cast<size_t>(d), 0);
    cv_seed = DeriveSeed(learner_seed, "cv");
  }

  EmbeddingCvResult Search(CvSearch search) const {
    EmbeddingCvOptions options;
    options.search = search;
    return CrossValidateEmbedding(batch.x, batch.actions, batch.x_next, rollouts, groups,
                                  state_lengths, action_lengths, representers, state_lengths,
                                  options, cv_seed);
  }
  EmbeddingCvObjective Objective() const {
    const EmbeddingCvOptions options;
    const std::vector<int> evaluation = SeededSubset(static_cast<int>(representers.rows()),
                                                     options.evaluation_representers, cv_seed);
    return EmbeddingCvObjective(batch.x, batch.actions, batch.x_next, rollouts, groups,
                                state_lengths, action_lengths, SelectRows(representers, evaluation),
                                state_lengths, options);
  }
};

const ConvergedCv& Converged() {
  static const ConvergedCv cv;
  return cv;
}

// Argument: 0 = Nelder-Mead (the default), 1 = quasi-Newton. One cold search per iteration.
void BM_CvSearch(benchmark::State& state) {
  const CvSearch search = state.range(0) == 0 ? CvSearch::kNelderMead : CvSearch::kQuasiNewton;
  const ConvergedCv& cv = Converged();
  EmbeddingCvResult result;
  for (auto _ : state) {
    result = cv.Search(search);
    benchmark::DoNotOptimize(result.theta.data());
  }
  state.counters["evaluations"] = result.evaluations;
  state.counters["error"] = result.error;
  state.counters["lambda"] = result.parameters.lambda;
  state.counters["log_state_multiplier"] = result.theta[0];
  state.counters["log_action_multiplier"] = result.theta[1];
  state.counters["n"] = static_cast<double>(cv.batch.x.rows());
  state.SetLabel(search == CvSearch::kNelderMead ? "nelder_mead" : "quasi_newton");
}

// Argument: 0 = the value alone, 1 = value and gradient, at the search's start.
void BM_CvEvaluation(benchmark::State& state) {
  static const EmbeddingCvObjective objective = Converged().Objective();
  const Eigen::VectorXd theta = objective.Start();
  Eigen::VectorXd gradient;
  double sink = 0.0;
  for (auto _ : state) {
    sink += state.range(0) == 0 ? objective(theta) : objective.ValueAndGradient(theta, &gradient);
  }
  benchmark::DoNotOptimize(sink);
  state.SetLabel(state.range(0) == 0 ? "value" : "value and gradient");
}

BENCHMARK(BM_CvEvaluation)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CvSearch)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(5);

}  // namespace
}  // namespace srl::runtime::learn
