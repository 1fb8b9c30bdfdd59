// Training and encoding rates of the autoencoders on 1500 x 800 inputs (the pendulum window),
// against the machine's own matrix-product rate. Run with
//   srl_encode_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Counters: FLOP/s of the dense products (counted below), of_gemm = that rate over the rate of
// a plain 1024^3 float product (Eigen, one thread), s_per_sample = time per training sample
// (per epoch) or per encoded image.
//
// Cost model, per sample, for a dense layer y = x W + b with W in x out:
//   forward 2 in out; backward 4 in out (weight gradient x^T dy: 2 in out, input gradient
//   dy W^T: 2 in out), without the input gradient for the layer that reads the data.
// VAE 800-512-5-512-800 (learned sigma heads):
//   W = 800*512 (enc) + 2*512*5 (mu, sigma heads) + 5*512 (dec) + 2*512*800 (mean, log var)
//     = 1,236,480; per sample 6 W - 2 * 800*512 = 6,599,680 FLOP; per epoch of 1500: 9.90 GFLOP.
//   Of these, 8 products of 100 x 800 x 512 per minibatch of 100 (forward of enc, mean,
//   log var; both backward products of mean and log var; the weight gradient of enc) carry
//   99.3 %: the rate of those shapes (BM_FloatProduct/100/800/512 and its transposes) bounds it.
// DAE 800-120-50-10, tied (each encoder matrix used twice):
//   W_enc = 96,000 + 6,000 + 500 = 102,500; per sample 12 W_enc - 2 * 96,000 = 1,038,000 FLOP;
//   per epoch of 1500: 1.56 GFLOP.
// Encoding 1500 images with the VAE: 2 * (800*512 + 512*5) * 1500 = 1.24 GFLOP.
// Not counted: element-wise work (activations, the Gaussian likelihood, Adam on 1.24 M
// parameters per step), which is what separates of_gemm from 1.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <ctime>
#include <vector>

#include "runtime/encode/encoder.h"
#include "runtime/encode/nn_adam.h"
#include "runtime/encode/nn_dae.h"
#include "runtime/encode/nn_vae.h"

namespace srl::runtime::encode {
namespace {

constexpr int kSamples = 1500;
constexpr int kInput = 800;
constexpr int kBatch = 100;
constexpr double kVaeEpochFlops = 6'599'680.0 * kSamples;
constexpr double kDaeEpochFlops = 1'038'000.0 * kSamples;
constexpr double kVaeEncodeFlops = 2.0 * (800 * 512 + 512 * 5) * kSamples;

// Deterministic inputs in [0, 1) from our own stream.
template <typename M>
M Inputs(Eigen::Index rows, Eigen::Index cols, uint64_t seed) {
  Rng rng = MakeStream(seed, "bench");
  M x(rows, cols);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    x.data()[i] = static_cast<typename M::Scalar>(Uniform01(rng));
  }
  return x;
}

// C = A B for 1024^3 floats: the reference rate (median of 5 timed products), in process CPU
// time like the benchmark's own rates, so that a loaded machine does not skew the fraction.
double GemmRate() {
  static const double rate = [] {
    const int n = 1024;
    const auto a = Inputs<Eigen::MatrixXf>(n, n, 1), b = Inputs<Eigen::MatrixXf>(n, n, 2);
    Eigen::MatrixXf c(n, n);
    std::vector<double> seconds;
    for (int k = 0; k < 6; ++k) {
      const std::clock_t start = std::clock();
      c.noalias() = a * b;
      benchmark::DoNotOptimize(c.data());
      seconds.push_back(static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC);
    }
    seconds.erase(seconds.begin());  // warm-up
    std::nth_element(seconds.begin(), seconds.begin() + 2, seconds.end());
    return 2.0 * n * n * n / seconds[2];
  }();
  return rate;
}

void SetRates(benchmark::State& state, double flops, double samples) {
  using benchmark::Counter;
  state.counters["FLOP/s"] = Counter(flops, Counter::kIsIterationInvariantRate);
  state.counters["of_gemm"] = Counter(flops / GemmRate(), Counter::kIsIterationInvariantRate);
  state.counters["s_per_sample"] =
      Counter(samples, Counter::kIsIterationInvariantRate | Counter::kInvert);
}

// The machine's product rate, C (M x N) = A (M x K) B (K x N), in float and double, at the
// training's shapes and square. `Layout` picks the storage of A and C (the weights B stay
// column-major, as in the parameter vector): RowMajor is how the networks hold a minibatch.
template <typename Scalar, int Layout>
void BM_Product(benchmark::State& state) {
  using Weights = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Data = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Layout>;
  const Eigen::Index m = state.range(0), k = state.range(1), n = state.range(2);
  const auto a = Inputs<Data>(m, k, 1);
  const auto b = Inputs<Weights>(k, n, 2);
  Data c(m, n);
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["FLOP/s"] = benchmark::Counter(2.0 * static_cast<double>(m * k * n),
                                                benchmark::Counter::kIsIterationInvariantRate);
}
void ProductShapes(benchmark::internal::Benchmark* b) {
  b->Args({100, 800, 512})->Args({100, 512, 800})->Args({1024, 1024, 1024});
  b->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_Product<float, Eigen::RowMajor>)->Apply(ProductShapes);
BENCHMARK(BM_Product<float, Eigen::ColMajor>)->Apply(ProductShapes);
BENCHMARK(BM_Product<double, Eigen::RowMajor>)->Apply(ProductShapes);
BENCHMARK(BM_Product<double, Eigen::ColMajor>)->Apply(ProductShapes);

// The backward products of a 512 -> 800 layer on a minibatch held as the networks hold it:
// dx (100 x 512) = dy W^T and dW (512 x 800) += x^T dy.
void BM_BackwardProducts(benchmark::State& state) {
  const auto dy = Inputs<Mat<float>>(kBatch, kInput, 1);
  const auto x = Inputs<Mat<float>>(kBatch, 512, 2);
  const auto w = Inputs<WeightMat<float>>(512, kInput, 3);
  Mat<float> dx(kBatch, 512);
  WeightMat<float> dw = WeightMat<float>::Zero(512, kInput);
  for (auto _ : state) {
    dx.noalias() = dy * w.transpose();
    dw.noalias() += x.transpose() * dy;
    benchmark::DoNotOptimize(dx.data());
    benchmark::DoNotOptimize(dw.data());
  }
  SetRates(state, 4.0 * kBatch * kInput * 512, kBatch);
}
BENCHMARK(BM_BackwardProducts)->Unit(benchmark::kMicrosecond);

// Adam on each block as the backward pass finishes it, as in training.
class AdamOnBlocks final : public GradientSink {
 public:
  AdamOnBlocks(Adam<float>& adam, Vec<float>& gradient, Vec<float>& params)
      : adam_(adam), gradient_(gradient), params_(params) {}
  void BlockReady(Eigen::Index offset, Eigen::Index count) override {
    adam_.Update(offset, count, gradient_, params_);
  }

 private:
  Adam<float>& adam_;
  Vec<float>& gradient_;
  Vec<float>& params_;
};

// One epoch of minibatch steps (loss, gradient, Adam) over pre-drawn batches and noise, with
// one workspace and Adam interleaved with the backward pass, as in training.
template <typename Network>
void RunEpochs(benchmark::State& state, const Network& network, double flops) {
  Rng rng = MakeStream(3, "bench");
  Vec<float> params = network.InitialParameters(rng);
  const auto x = Inputs<Mat<float>>(kSamples, kInput, 4);
  std::vector<Batch<float>> batches;
  for (int start = 0; start < kSamples; start += kBatch) {
    Batch<float> batch;
    batch.input = x.middleRows(start, kBatch);
    batch.target = batch.input;
    batch.weights = Vec<float>::Ones(kBatch);
    if (network.corrupts_input())
      batch.mask = (Inputs<Mat<float>>(kBatch, kInput, start).array() > 0.2f).cast<float>();
    if (network.samples_latent())
      batch.noise = Inputs<Mat<float>>(kBatch, network.latent_size(), start) * 2 -
                    Mat<float>::Ones(kBatch, network.latent_size());
    batches.push_back(std::move(batch));
  }
  Adam<float> adam(params.size(), AdamOptions{});
  Vec<float> gradient = Vec<float>::Zero(params.size());
  const auto workspace = network.MakeWorkspace();
  AdamOnBlocks step(adam, gradient, params);
  for (auto _ : state) {
    for (const Batch<float>& batch : batches) {
      adam.Begin();
      benchmark::DoNotOptimize(network.Loss(params, batch, &gradient, *workspace, &step));
      benchmark::DoNotOptimize(adam.End());
    }
  }
  SetRates(state, flops, kSamples);
}

void BM_VaeTrainingEpoch(benchmark::State& state) {
  RunEpochs(state, VaeNetwork<float>(kInput, {512}, 5, 0), kVaeEpochFlops);
}
BENCHMARK(BM_VaeTrainingEpoch)->Unit(benchmark::kMillisecond);

void BM_DaeTrainingEpoch(benchmark::State& state) {
  RunEpochs(state, DaeNetwork<float>(kInput, {120, 50}, 10, 0), kDaeEpochFlops);
}
BENCHMARK(BM_DaeTrainingEpoch)->Unit(benchmark::kMillisecond);

// Adam alone on the VAE's 1,236,480 parameters, all in cache (in training it runs on each
// block as the backward pass finishes it): one step per minibatch, 15 per epoch.
void BM_AdamStepVae(benchmark::State& state) {
  const Eigen::Index n = 1'236'480;
  Vec<float> params = Inputs<Vec<float>>(n, 1, 1);
  const Vec<float> gradient = Inputs<Vec<float>>(n, 1, 2);
  Adam<float> adam(n, AdamOptions{});
  for (auto _ : state) benchmark::DoNotOptimize(adam.Step(gradient, params));
  state.counters["params/s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_AdamStepVae)->Unit(benchmark::kMicrosecond);

// The whole Encoder::Train for range(0) epochs: conversion, split, corruption or noise drawn
// from the stream, minibatch gathering and the held-out evaluation (10 %) included.
void TrainThroughEncoder(benchmark::State& state, EncoderKind kind, double flops) {
  EncoderConfig config;
  config.kind = kind;
  config.latent = kind == EncoderKind::kVae ? 5 : 10;
  config.training.epochs = static_cast<int>(state.range(0));
  config.training.patience = 0;
  config.training.batch_size = kBatch;
  Rng init = MakeStream(5, "bench");
  auto encoder = MakeEncoder(config, init);
  TransitionData data;
  data.obs = Inputs<Eigen::MatrixXd>(kSamples, kInput, 6);
  Rng rng = MakeStream(7, "bench");
  for (auto _ : state) benchmark::DoNotOptimize(encoder->Train(data, config.training, rng));
  // The training rows only (90 %).
  SetRates(state, flops * 0.9 * config.training.epochs, 0.9 * kSamples * config.training.epochs);
}

void BM_VaeTrainCall(benchmark::State& state) {
  TrainThroughEncoder(state, EncoderKind::kVae, kVaeEpochFlops);
}
BENCHMARK(BM_VaeTrainCall)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);

void BM_DaeTrainCall(benchmark::State& state) {
  TrainThroughEncoder(state, EncoderKind::kDae, kDaeEpochFlops);
}
BENCHMARK(BM_DaeTrainCall)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);

void BM_VaeEncode(benchmark::State& state) {
  EncoderConfig config;
  config.kind = EncoderKind::kVae;
  Rng init = MakeStream(8, "bench");
  auto encoder = MakeEncoder(config, init);
  const auto x = Inputs<Eigen::MatrixXd>(kSamples, kInput, 9);
  for (auto _ : state) benchmark::DoNotOptimize(encoder->Encode(x));
  SetRates(state, kVaeEncodeFlops, kSamples);
}
BENCHMARK(BM_VaeEncode)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace srl::runtime::encode

BENCHMARK_MAIN();
