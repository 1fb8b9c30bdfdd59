// Timing of one NP-REPS update on a pendulum-sized window (30 roll-outs x 50 steps = 1500
// samples), per stage, for 5-dim features and 800-dim images; the dual with the exact Hessian
// against Ipopt's limited-memory mode; and a plain dgemm for reference GFLOP/s.
//
// Cost model at n = 1500, m = n + R = 1530, d = feature width, E = 300 CV representers,
// F = 300 random features, nA = nT = n/2 per fold (flops, multiply-add = 2):
//   kernels:   Kcur, Knext: 2 x 2 n m d           (d = 5: 4.6e7; d = 800: 7.3e9)
//   cv:        precomputed distances 2 x 2 (nA^2 + nA nT) d once, then per evaluation and fold
//              Cholesky nA^3/3 + solve 2 nA^2 E + product 2 E nA nT = 1.4e8 + 3.4e8 + 3.4e8
//              -> about 1.6e9 per evaluation, 2.5e11 for 150 evaluations
//   embedding: Ksa 2 n^2 (d + k), Cholesky n^3/3 = 1.1e9, solve with m right-hand sides
//              2 n^2 m = 6.9e9
//   dual:      subspace basis of D (r columns): sketch 2 n m w (w = 384: 1.8e9) and the Gram
//              eigenvectors; then per Ipopt iteration the exact Hessian n (1+r)^2 (rank update;
//              r = 191 on the latent window: 5.5e7, r = 342 on the converged one: 1.8e8) plus a
//              dense (1+r)^3/3 factorisation in MUMPS; the least-squares start one r x r
//              Cholesky. In all m variables it would be n (1+m)^2 = 3.5e9 per iteration.
//              Limited memory: 2 n r per evaluation plus the L-BFGS update
//   policy:    projection 2 n d F once; per evaluation and fold 2 nA F^2 + F^3/3 = 1.4e8
//              -> about 4e10 for 150 evaluations
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/core/atomic_file.h"
#include "runtime/core/errors.h"
#include "runtime/core/random.h"
#include "runtime/learn/dual.h"
#include "runtime/learn/dual_subspace.h"
#include "runtime/learn/embedding.h"
#include "runtime/learn/kernels.h"
#include "runtime/learn/npreps.h"
#include "runtime/learn/rff_policy.h"
#include "runtime/learn/weighted_gp.h"
#include "runtime/run/window_file.h"

namespace srl::runtime::learn {
namespace {

constexpr int kRollouts = 30;
constexpr int kSteps = 50;
constexpr double kDt = 0.05;
constexpr double kMaxTorque = 30.0;

// thetaddot = (g l m sin(theta) + a - k thetadot) / (m l^2 / 3), docs/algorithms.md 8.
Eigen::Vector2d Derivative(const Eigen::Vector2d& s, double torque) {
  const double g = 9.81, l = 0.5, m = 10.0, k = 0.25;
  return {s[1], (g * l * m * std::sin(s[0]) + torque - k * s[1]) / (m * l * l / 3.0)};
}

Eigen::Vector2d StepRk4(Eigen::Vector2d s, double torque) {
  const double h = kDt / 5.0;
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector2d k1 = Derivative(s, torque);
    const Eigen::Vector2d k2 = Derivative(s + 0.5 * h * k1, torque);
    const Eigen::Vector2d k3 = Derivative(s + 0.5 * h * k2, torque);
    const Eigen::Vector2d k4 = Derivative(s + h * k3, torque);
    s += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return s;
}

double Reward(const Eigen::Vector2d& s, double torque) {
  const double two_pi = 2.0 * std::numbers::pi;
  double theta = std::fmod(s[0] + 0.5 * std::numbers::pi, two_pi);
  if (theta < 0) theta += two_pi;
  theta -= 0.5 * std::numbers::pi;  // wrapped to [-pi/2, 3pi/2)
  return -10.0 * theta * theta - 0.1 * s[1] * s[1] - 1e-3 * torque * torque;
}

Eigen::VectorXd LatentFeatures(const Eigen::Vector2d& s, const Eigen::Vector2d&) {
  Eigen::VectorXd f(5);
  f << std::sin(s[0]), std::cos(s[0]), s[1] / 5.0, std::sin(2 * s[0]), std::cos(2 * s[0]);
  return f;
}

// Closed-form blurred rod: exp(-v^2 / 2 sigma^2) [Phi((L - u)/sigma) - Phi(-u/sigma)].
Eigen::VectorXd RodImage(double theta) {
  const int w = 20;
  const double length = 0.4 * w, sigma = 0.2 * w, centre = 0.5 * w;
  auto cdf = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  const double ux = std::sin(theta), uy = std::cos(theta);
  Eigen::VectorXd image(w * w);
  for (int row = 0; row < w; ++row) {
    for (int col = 0; col < w; ++col) {
      const double px = col + 0.5 - centre, py = centre - (row + 0.5);  // y axis up
      const double u = px * ux + py * uy, v = -px * uy + py * ux;
      image[row * w + col] =
          std::exp(-v * v / (2 * sigma * sigma)) * (cdf((length - u) / sigma) - cdf(-u / sigma));
    }
  }
  return image / 0.6827;  // about the peak value, so intensities are near [0, 1]
}

Eigen::VectorXd ImageFeatures(const Eigen::Vector2d& s, const Eigen::Vector2d& before) {
  const Eigen::VectorXd now = RodImage(s[0]);
  Eigen::VectorXd f(800);
  f << now, now - RodImage(before[0]);
  return f;
}

template <typename FeatureFn>
SampleBatch MakeBatch(FeatureFn features, uint64_t seed, int rollouts = kRollouts) {
  Rng rng(seed);
  const int n = rollouts * kSteps;
  const int d = static_cast<int>(features(Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()).size());
  SampleBatch batch;
  batch.x.resize(n, d);
  batch.x_next.resize(n, d);
  batch.actions.resize(n, 1);
  batch.rewards.resize(n);
  batch.gamma = 0.98;
  if (d == 800) batch.layout.block_sizes = {400, 400};
  int i = 0;
  for (int r = 0; r < rollouts; ++r) {
    Eigen::Vector2d s(std::numbers::pi + Normal(rng, 0.0, 0.1), 0.0), before = s;
    for (int t = 0; t < kSteps; ++t, ++i) {
      const double torque = std::clamp(Normal(rng, 0.0, kMaxTorque), -kMaxTorque, kMaxTorque);
      const double executed = torque + Normal(rng, 0.0, std::sqrt(1.0 / kDt));
      const Eigen::Vector2d next = StepRk4(s, executed);
      batch.x.row(i) = features(s, before).transpose();
      batch.x_next.row(i) = features(next, s).transpose();
      batch.actions(i, 0) = torque;
      batch.rewards[i] = Reward(s, torque);
      batch.rollout_id.push_back(r);
      before = s;
      s = next;
    }
  }
  return batch;
}

const SampleBatch& LatentBatch(int rollouts = kRollouts) {
  static const SampleBatch batch = MakeBatch(LatentFeatures, 7);
  static const SampleBatch twice = MakeBatch(LatentFeatures, 7, 2 * kRollouts);
  return rollouts == kRollouts ? batch : twice;
}
const SampleBatch& ImageBatch() {
  static const SampleBatch batch = MakeBatch(ImageFeatures, 7);
  return batch;
}

// A converged window of a real run, as `srl run --save-windows` wrote it: pendulum_state
// seed-3 (run seed 12773366489153039575), the window of update 20, where the run's eta was
// 0.74 (15-20 in the first updates) and the dual took 97 Ipopt iterations with the Newton
// fall-back (10 in the first updates). The run's learner seed is used, so the CV chooses what
// it chose in the run.
constexpr uint64_t kConvergedRunSeed = 12773366489153039575ull;
const SampleBatch& ConvergedBatch() {
  static const SampleBatch batch = [] {
    std::string error;
    const std::string path = SRL_SOURCE_DIR "/bench/learn/data/pendulum_state_converged.csv";
    std::optional<SampleBatch> b = ParseWindowCsv(ReadFile(path), &error);
    if (!b) throw std::runtime_error(path + ": " + error);
    b->gamma = 0.98;
    return *b;
  }();
  return batch;
}
uint64_t ConvergedLearnerSeed() { return DeriveSeed(kConvergedRunSeed, "learner"); }

void RunUpdate(benchmark::State& state, const SampleBatch& batch, HessianMode mode,
               uint64_t seed = 11, const SearchOptimum& previous = {}) {
  NpRepsConfig config;
  config.hessian = mode;
  StageSeconds total;
  UpdateReport last;
  for (auto _ : state) {
    UpdateResult result =
        NpRepsUpdate(config, batch, Eigen::VectorXd::Constant(1, kMaxTorque), seed, previous);
    benchmark::DoNotOptimize(result.policy);
    const StageSeconds& s = result.report.cpu_seconds;
    total.kernels += s.kernels;
    total.cv += s.cv;
    total.embedding += s.embedding;
    total.dual += s.dual;
    total.policy += s.policy;
    last = result.report;
  }
  const double runs = static_cast<double>(state.iterations());
  // CPU seconds per stage: the machine is shared, so wall time overstates the work.
  state.counters["kernels_s"] = total.kernels / runs;
  state.counters["cv_s"] = total.cv / runs;
  state.counters["embedding_s"] = total.embedding / runs;
  state.counters["dual_s"] = total.dual / runs;
  state.counters["policy_s"] = total.policy / runs;
  state.counters["dual_iterations"] = last.solver_iterations;
  state.counters["kl"] = last.kl;
  state.counters["ess"] = last.ess;
  state.counters["violation"] = last.max_feature_violation;
  state.counters["lambda"] = last.lambda;
  state.counters["accepted"] = last.dual_accepted ? 1 : 0;
  state.counters["cv_evaluations"] = last.cv_evaluations;
  state.counters["policy_evaluations"] = last.policy.evaluations;
  state.counters["n"] = last.n;
  state.counters["core_s"] = (total.kernels + total.embedding + total.dual) / runs;
  state.counters["update_s"] =
      (total.kernels + total.cv + total.embedding + total.dual + total.policy) / runs;
}

// Arguments: Hessian mode, roll-outs of 50 steps (30: n = 1500; 60: n = 3000).
void BM_NpRepsUpdateLatent(benchmark::State& state) {
  RunUpdate(state, LatentBatch(static_cast<int>(state.range(1))),
            static_cast<HessianMode>(state.range(0)));
}
// An update after a run's first (warm_start = on, the default): both searches start from the
// previous update's optima, here those of the latent window drawn with another seed.
void BM_NpRepsUpdateLatentWarm(benchmark::State& state) {
  static const SearchOptimum previous = NpRepsUpdate(NpRepsConfig{}, MakeBatch(LatentFeatures, 8),
                                                     Eigen::VectorXd::Constant(1, kMaxTorque), 11)
                                            .report.optimum;
  RunUpdate(state, LatentBatch(), static_cast<HessianMode>(state.range(0)), 11, previous);
}
void BM_NpRepsUpdateImage(benchmark::State& state) {
  RunUpdate(state, ImageBatch(), static_cast<HessianMode>(state.range(0)));
}
void BM_NpRepsUpdateConverged(benchmark::State& state) {
  RunUpdate(state, ConvergedBatch(), static_cast<HessianMode>(state.range(0)),
            ConvergedLearnerSeed());
}

// The dual alone on a window's D (CV'd embedding as the update chooses it).
DualProblem DualOf(const SampleBatch& batch, uint64_t seed) {
  NpRepsConfig config;
  const UpdateReport report =
      NpRepsUpdate(config, batch, Eigen::VectorXd::Constant(1, kMaxTorque), seed).report;
  const Rollouts rollouts = SplitRollouts(batch.rollout_id);
  const Eigen::MatrixXd representers =
      RepresenterStates(batch.x, batch.x_next, rollouts, RepresenterSet::kAll);
  const Eigen::VectorXd ks = ExpandGroupLengths(batch.layout, static_cast<int>(batch.x.cols()),
                                                report.state_kernel_lengths);
  const BellmanBlocks blocks =
      ComputeBellmanBlocks(batch.x, batch.x_next, rollouts, representers, ks);
  const TransitionEmbedding embedding(
      batch.x, batch.actions,
      {report.embedding_state_lengths, report.embedding_action_lengths, report.lambda});
  DualProblem p;
  p.bellman = BellmanErrorMatrix(embedding, blocks, batch.gamma);
  p.rewards = batch.rewards;
  p.epsilon = NpRepsConfig{}.epsilon;
  p.ridge = NpRepsConfig{}.ridge;
  return p;
}
// The latent window's dual (the exploration window: eta about 20).
const DualProblem& LatentDual() {
  static const DualProblem problem = DualOf(LatentBatch(), 11);
  return problem;
}
// The converged window's dual (eta about 0.7).
const DualProblem& ConvergedDual() {
  static const DualProblem problem = DualOf(ConvergedBatch(), ConvergedLearnerSeed());
  return problem;
}

// Solves `problem` once per iteration and reports the last solution's counters.
void TimeDual(benchmark::State& state, const DualProblem& problem,
              const DualSolverOptions& options) {
  DualSolution s;
  for (auto _ : state) {
    try {
      s = SolveDual(problem, options);
    } catch (const NumericalError& error) {
      state.SkipWithError(error.what());
      return;
    }
    // The whole struct: given a double, GCC may pass the asm a register and garble it.
    benchmark::DoNotOptimize(s);
  }
  state.counters["iterations"] = s.solver_iterations;
  state.counters["eta"] = s.eta;
  state.counters["dual_value"] = s.dual_value;
  state.counters["kl"] = s.kl;
  state.counters["violation"] = s.max_feature_violation;
  state.counters["rank"] = s.subspace_rank;
  state.counters["gap_bound"] = s.subspace_gap_bound;
  state.counters["newton"] = s.status.fallback == DualFallback::kNotUsed ? 0 : 1;
}

void BM_Dual(benchmark::State& state) {
  DualSolverOptions options;
  options.hessian = static_cast<HessianMode>(state.range(0));
  // L-BFGS needs thousands of iterations on kernel duals; allow them, to compare at equal g*.
  options.max_iterations = 5000;
  options.subspace_power_iterations = static_cast<int>(state.range(1));
  options.subspace_width = static_cast<int>(state.range(2));
  TimeDual(state, LatentDual(), options);
}

// The dual of the converged window with the run's options (Ipopt's 50 iterations, then the
// Newton fall-back), at the default cut of D's spectrum and at the earlier 1e-7.
void BM_DualConverged(benchmark::State& state) {
  DualSolverOptions options;
  options.hessian = static_cast<HessianMode>(state.range(0));
  // 0: the default cut of D's spectrum (1e-4 s_1); k > 0: 10^-k.
  if (state.range(1) > 0)
    options.subspace_tolerance = std::pow(10.0, -static_cast<double>(state.range(1)));
  TimeDual(state, ConvergedDual(), options);
}

// The subspace of alpha alone: a randomised range finder of D's row space (docs/learner.md).
void BM_RowSpaceBasis(benchmark::State& state) {
  const DualProblem& problem = state.range(2) == 0 ? LatentDual() : ConvergedDual();
  internal::RowSpaceBasis basis;
  for (auto _ : state) {
    basis = internal::ComputeRowSpaceBasis(problem.bellman, DualSolverOptions{}.subspace_tolerance,
                                           static_cast<int>(state.range(0)),
                                           static_cast<int>(state.range(1)));
    benchmark::DoNotOptimize(basis.v.data());
  }
  state.counters["rank"] = static_cast<double>(basis.v.cols());
  state.counters["width"] = basis.sketch_width;
}

// One fold of the embedding CV at its real size (nA = nT = 750 samples, E = 300 evaluation
// representers), by two routes. Argument 0: an evaluation as learn::EmbeddingCvObjective does
// it, which every (bandwidths, lambda) point pays: kernel exp, Cholesky nA^3/3, solve 2 nA^2 E,
// product 2 E nA nT (8.2e8 flops). Argument 1: the route that makes lambda cheap, paid once
// per bandwidth point: kernel exp, symmetric eigendecomposition K = U S U^T (LAPACK through
// Eigen, about 9 nA^3 with vectors), P = U^T G (2 nA^2 E), Q = U^T C (2 nA^2 nT) and the
// Gram matrices P P^T, Q Q^T (2 nA^2 (E + nT)); after it, every lambda costs O(nA^2) (the
// error is d^T (P P^T o Q Q^T) d - 2 c^T d + const with d = 1 / (s + lambda)). The search
// over the bandwidths alone still needs a few dozen points, so the second route is cheaper
// only if it costs less than about two evaluations (docs/learner.md, Measurements).
void BM_CvFoldRoutes(benchmark::State& state) {
  constexpr Eigen::Index kTrain = 750, kTest = 750, kEval = 300;
  Rng rng(11);
  auto points = [&](Eigen::Index rows) {
    Eigen::MatrixXd p(rows, 4);
    for (Eigen::Index i = 0; i < p.size(); ++i) p.data()[i] = Normal(rng, 0.0, 1.0);
    return p;
  };
  const Eigen::MatrixXd a = points(kTrain), t = points(kTest), e = points(kEval);
  const Eigen::VectorXd lengths = Eigen::VectorXd::Constant(4, 1.0);
  const Eigen::MatrixXd d_train = ScaledSquaredDistances(a, a, lengths);
  const Eigen::MatrixXd d_cross = ScaledSquaredDistances(a, t, lengths);
  const Eigen::MatrixXd g = GaussianKernel(a, e, lengths);       // nA x E
  const Eigen::MatrixXd e_test = GaussianKernel(e, t, lengths);  // E x nT
  const double lambda = 1e-2;
  double sink = 0.0;
  for (auto _ : state) {
    Eigen::MatrixXd k = (-0.5 * d_train).array().exp().matrix();
    const Eigen::MatrixXd c = (-0.5 * d_cross).array().exp().matrix();
    if (state.range(0) == 0) {
      k.diagonal().array() += lambda;
      const Eigen::LLT<Eigen::MatrixXd> llt(k);
      const Eigen::MatrixXd w = llt.solve(g);
      Eigen::MatrixXd residual = e_test;
      residual.noalias() -= w.transpose() * c;
      sink += residual.squaredNorm();
    } else {
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(k);
      const Eigen::MatrixXd p = eig.eigenvectors().transpose() * g;
      const Eigen::MatrixXd q = eig.eigenvectors().transpose() * c;
      Eigen::MatrixXd pp = Eigen::MatrixXd::Zero(kTrain, kTrain), qq = pp;
      pp.selfadjointView<Eigen::Lower>().rankUpdate(p);
      qq.selfadjointView<Eigen::Lower>().rankUpdate(q);
      sink += pp(0, 0) + qq(0, 0) + eig.eigenvalues()[0];
    }
  }
  benchmark::DoNotOptimize(sink);
  state.SetLabel(state.range(0) == 0 ? "one evaluation" : "eigendecomposition per bandwidth");
}

// Reference: one n x n x n product, 2 n^3 flops.
void BM_Dgemm(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  Rng rng(3);
  Eigen::MatrixXd a(n, n), b(n, n), c(n, n);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = Normal(rng, 0.0, 1.0);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = Normal(rng, 0.0, 1.0);
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["GFLOPs"] = benchmark::Counter(
      2.0 * static_cast<double>(n * n * n) * static_cast<double>(state.iterations()) * 1e-9,
      benchmark::Counter::kIsRate);
}

// How closely F random Fourier features follow the exact weighted GP they approximate, with
// the weights and hyper-parameters of a real update of the latent window (n = 1500): relative
// error of the predictive variance and error of the mean in units of sigma_n, on the window's
// states and on 500 states drawn uniformly (angle in [-pi, pi), velocity in [-8, 8] rad/s).
// Cost: RFF fit 2 n F^2 + F^3 / 3, GP n^3 / 3 + 2 n^2 (n + probes).
void BM_RffAgainstExactGp(benchmark::State& state) {
  const int features = static_cast<int>(state.range(0));
  const SampleBatch& batch = LatentBatch();
  static const UpdateReport report =
      NpRepsUpdate(NpRepsConfig{}, batch, Eigen::VectorXd::Constant(1, kMaxTorque), 11).report;
  const PolicyHyperParameters& h = report.policy;
  static const Eigen::MatrixXd away = [] {
    Rng rng(5);
    Eigen::MatrixXd out(500, 5);
    for (int i = 0; i < 500; ++i) {
      const Eigen::Vector2d s(UniformReal(rng, -std::numbers::pi, std::numbers::pi),
                              UniformReal(rng, -8.0, 8.0));
      out.row(i) = LatentFeatures(s, s).transpose();
    }
    return out;
  }();
  const WeightedGp gp(batch.x, batch.actions, report.weights, h.lengths, h.prior_std, h.noise_std);
  const RandomFourierFeatures rff(5, features, 13);
  for (auto _ : state) {
    const BayesianLinearFit fit = FitTemperedRegression(rff.Map(batch.x, h.lengths), batch.actions,
                                                        report.weights, h.prior_std, h.noise_std);
    auto compare = [&](const Eigen::MatrixXd& x, const char* where) {
      const Eigen::MatrixXd phi = rff.Map(x, h.lengths);
      const Eigen::ArrayXd exact = gp.Variance(x).array();
      const Eigen::ArrayXd relative = (PredictiveVariance(fit, phi).array() - exact) / exact;
      const Eigen::ArrayXd mean = (PredictiveMean(fit, phi) - gp.Mean(x)).col(0).array().abs();
      state.counters[std::string(where) + "_var_rel_err_mean"] = relative.abs().mean();
      state.counters[std::string(where) + "_var_rel_err_max"] = relative.abs().maxCoeff();
      state.counters[std::string(where) + "_mean_err_sn"] = mean.mean() / h.noise_std;
      state.counters[std::string(where) + "_gp_std"] = exact.sqrt().mean();
    };
    compare(batch.x, "window");
    compare(away, "away");
  }
  state.counters["sigma_n"] = h.noise_std;
  state.counters["sigma_p"] = h.prior_std;
}

// The policy fit alone (cold search, the update's weights), regressed on the draws (0) or on
// the executed actions with those at the limit censored (1), on the latent window (0: draws
// of N(0, u_max^2), 32 % of actions at the limit) and the converged one (1, 25 %). A censored fit adds
// EM iterations of 2 n F (prediction) + 2 n F (Phi^T W t) + 2 F^2 (solve) = 1.9e6 flops each
// to every evaluation's 2 nA F^2 + F^3 / 3 = 1.4e8, so it costs 1 + iterations / 70 times as
// much.
void BM_PolicyFit(benchmark::State& state) {
  const bool converged = state.range(0) == 1;
  const bool censored = state.range(1) == 1;
  const SampleBatch& batch = converged ? ConvergedBatch() : LatentBatch();
  const uint64_t seed = converged ? ConvergedLearnerSeed() : 11;
  const Eigen::VectorXd limit = Eigen::VectorXd::Constant(1, kMaxTorque);
  static UpdateReport reports[2];
  UpdateReport& report = reports[converged];
  if (report.weights.size() == 0) report = NpRepsUpdate(NpRepsConfig{}, batch, limit, seed).report;
  const Eigen::MatrixXd& draws =
      batch.sampled_actions.size() > 0 ? batch.sampled_actions : batch.actions;
  const CensoredSides sides = CensoredSidesOf(batch.actions, limit);
  const Eigen::VectorXd base = MedianRuleGroupLengths(batch.x, batch.layout, 1.0, 3);
  RffPolicyFit fit;
  for (auto _ : state) {
    fit = FitRffPolicy(batch.x, censored ? batch.actions : draws, report.weights,
                       SplitRollouts(batch.rollout_id), base, limit, RffPolicyOptions{}, 5,
                       censored ? &sides : nullptr);
    benchmark::DoNotOptimize(fit.policy);
  }
  state.counters["evaluations"] = fit.hyper.evaluations;
  state.counters["newton_iterations"] = fit.censored_iterations;
  state.counters["at_limit"] =
      static_cast<double>((sides != 0).count()) / static_cast<double>(sides.size());
  state.counters["sigma_n"] = fit.hyper.noise_std;
  state.SetLabel(std::string(converged ? "converged" : "latent") +
                 (censored ? ", censored" : ", draws"));
}

BENCHMARK(BM_Dgemm)->Arg(1500)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CvFoldRoutes)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RffAgainstExactGp)
    ->Arg(300)
    ->Arg(1000)
    ->Arg(3000)
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK(BM_PolicyFit)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(3);
// Sketch width x power iterations x window (0: latent, 1: converged).
BENCHMARK(BM_RowSpaceBasis)
    ->ArgsProduct({{192, 256, 384, 512}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Dual)
    ->Args({static_cast<int>(HessianMode::kExact), 0, 384})
    ->Args({static_cast<int>(HessianMode::kExact), 1, 384})
    ->Args({static_cast<int>(HessianMode::kExact), 2, 384})
    ->Args({static_cast<int>(HessianMode::kExact), 0, 512})
    ->Args({static_cast<int>(HessianMode::kLimitedMemory), 2, 384})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK(BM_NpRepsUpdateLatent)
    ->Args({static_cast<int>(HessianMode::kExact), kRollouts})
    ->Args({static_cast<int>(HessianMode::kExact), 2 * kRollouts})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK(BM_DualConverged)
    ->Args({static_cast<int>(HessianMode::kExact), 0})
    ->Args({static_cast<int>(HessianMode::kExact), 7})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK(BM_NpRepsUpdateConverged)
    ->Arg(static_cast<int>(HessianMode::kExact))
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK(BM_NpRepsUpdateLatentWarm)
    ->Arg(static_cast<int>(HessianMode::kExact))
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK(BM_NpRepsUpdateImage)
    ->Arg(static_cast<int>(HessianMode::kExact))
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(3);

}  // namespace
}  // namespace srl::runtime::learn

BENCHMARK_MAIN();
