// Training and encoding rates of the autoencoders on 1500 x 800 inputs (the pendulum window),
// against a plain large float matrix product. Run with
//   srl_encode_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Counters: FLOP/s of the dense products (counted below) and the fraction of the plain
// product's rate.
//
// Cost model, per sample, for dense layers with weight counts W_l (in x out):
//   forward 2 W_l, weight gradient 2 W_l, input gradient 2 W_l (not for the first layer).
// VAE 800-512-5-512-800 (learned sigma heads):
//   W = 800*512 (enc) + 2*512*5 (mu, sigma heads) + 5*512 (dec) + 2*512*800 (mean, log var)
//     = 1,236,480; per sample 6 W - 2 * 800*512 = 6,599,680 FLOP; per epoch of 1500: 9.90 GFLOP.
// DAE 800-120-50-10, tied (each encoder matrix used twice):
//   W_enc = 96,000 + 6,000 + 500 = 102,500; per sample 12 W_enc - 2 * 96,000 = 1,038,000 FLOP;
//   per epoch of 1500: 1.56 GFLOP.
// Encoding 1500 images with the VAE: 2 * (800*512 + 512*5) * 1500 = 1.24 GFLOP.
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
Mat<float> Inputs(int rows, int cols, uint64_t seed) {
  Rng rng = MakeStream(seed, "bench");
  Mat<float> x(rows, cols);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(Uniform01(rng));
  return x;
}

// C = A B for 1024^3 floats: the reference rate (median of 5 timed products), in process CPU
// time like the benchmark's own rates, so that a loaded machine does not skew the fraction.
double PlainProductRate() {
  static const double rate = [] {
    const int n = 1024;
    const Mat<float> a = Inputs(n, n, 1), b = Inputs(n, n, 2);
    Mat<float> c(n, n);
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

void SetRates(benchmark::State& state, double flops) {
  state.counters["FLOP/s"] =
      benchmark::Counter(flops, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["of_product"] =
      benchmark::Counter(flops / PlainProductRate(), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_PlainFloatProduct(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Mat<float> a = Inputs(n, n, 1), b = Inputs(n, n, 2);
  Mat<float> c(n, n);
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["FLOP/s"] =
      benchmark::Counter(2.0 * n * n * n, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PlainFloatProduct)->Arg(1024)->Unit(benchmark::kMillisecond);

// The VAE's largest product in both layouts: samples as rows, (100 x 800) (800 x 512), or as
// columns, (512 x 800) (800 x 100).
void BM_BatchProductSamplesAsRows(benchmark::State& state) {
  const Mat<float> x = Inputs(kBatch, kInput, 1), w = Inputs(kInput, 512, 2);
  Mat<float> y(kBatch, 512);
  for (auto _ : state) {
    y.noalias() = x * w;
    benchmark::DoNotOptimize(y.data());
  }
  SetRates(state, 2.0 * kBatch * kInput * 512);
}
BENCHMARK(BM_BatchProductSamplesAsRows)->Unit(benchmark::kMicrosecond);

void BM_BatchProductSamplesAsColumns(benchmark::State& state) {
  const Mat<float> x = Inputs(kInput, kBatch, 1), w = Inputs(512, kInput, 2);
  Mat<float> y(512, kBatch);
  for (auto _ : state) {
    y.noalias() = w * x;
    benchmark::DoNotOptimize(y.data());
  }
  SetRates(state, 2.0 * kBatch * kInput * 512);
}
BENCHMARK(BM_BatchProductSamplesAsColumns)->Unit(benchmark::kMicrosecond);

// One epoch of minibatch steps (loss, gradient, Adam) over pre-drawn batches and noise.
template <typename Network>
void RunEpochs(benchmark::State& state, const Network& network, double flops) {
  Rng rng = MakeStream(3, "bench");
  Vec<float> params = network.InitialParameters(rng);
  const Mat<float> x = Inputs(kSamples, kInput, 4);
  std::vector<Batch<float>> batches;
  for (int start = 0; start < kSamples; start += kBatch) {
    Batch<float> batch;
    batch.input = x.middleRows(start, kBatch);
    batch.target = batch.input;
    batch.weights = Vec<float>::Ones(kBatch);
    if (network.corrupts_input())
      batch.mask = (Inputs(kBatch, kInput, start).array() > 0.2f).cast<float>();
    if (network.samples_latent())
      batch.noise = Inputs(kBatch, network.latent_size(), start) * 2 -
                    Mat<float>::Ones(kBatch, network.latent_size());
    batches.push_back(std::move(batch));
  }
  Adam<float> adam(params.size(), AdamOptions{});
  Vec<float> gradient(params.size());
  for (auto _ : state) {
    for (const Batch<float>& batch : batches) {
      gradient.setZero();
      benchmark::DoNotOptimize(network.Loss(params, batch, &gradient));
      adam.Step(gradient, params);
    }
  }
  SetRates(state, flops);
}

void BM_VaeTrainingEpoch(benchmark::State& state) {
  RunEpochs(state, VaeNetwork<float>(kInput, {512}, 5, 0), kVaeEpochFlops);
}
BENCHMARK(BM_VaeTrainingEpoch)->Unit(benchmark::kMillisecond);

void BM_DaeTrainingEpoch(benchmark::State& state) {
  RunEpochs(state, DaeNetwork<float>(kInput, {120, 50}, 10, 0), kDaeEpochFlops);
}
BENCHMARK(BM_DaeTrainingEpoch)->Unit(benchmark::kMillisecond);

// The whole Encoder::Train for one epoch: conversion, split, corruption or noise drawn from
// the stream, minibatch gathering and the held-out evaluation (10 %) included.
void TrainThroughEncoder(benchmark::State& state, EncoderKind kind, double flops) {
  EncoderConfig config;
  config.kind = kind;
  config.latent = kind == EncoderKind::kVae ? 5 : 10;
  config.training.epochs = 1;
  config.training.batch_size = kBatch;
  Rng init = MakeStream(5, "bench");
  auto encoder = MakeEncoder(config, init);
  TransitionData data;
  data.obs = Inputs(kSamples, kInput, 6).cast<double>();
  Rng rng = MakeStream(7, "bench");
  for (auto _ : state) benchmark::DoNotOptimize(encoder->Train(data, config.training, rng));
  SetRates(state, flops * 0.9);  // the training rows only
}

void BM_VaeTrainCall(benchmark::State& state) {
  TrainThroughEncoder(state, EncoderKind::kVae, kVaeEpochFlops);
}
BENCHMARK(BM_VaeTrainCall)->Unit(benchmark::kMillisecond);

void BM_DaeTrainCall(benchmark::State& state) {
  TrainThroughEncoder(state, EncoderKind::kDae, kDaeEpochFlops);
}
BENCHMARK(BM_DaeTrainCall)->Unit(benchmark::kMillisecond);

void BM_VaeEncode(benchmark::State& state) {
  EncoderConfig config;
  config.kind = EncoderKind::kVae;
  Rng init = MakeStream(8, "bench");
  auto encoder = MakeEncoder(config, init);
  const Eigen::MatrixXd x = Inputs(kSamples, kInput, 9).cast<double>();
  for (auto _ : state) benchmark::DoNotOptimize(encoder->Encode(x));
  SetRates(state, kVaeEncodeFlops);
}
BENCHMARK(BM_VaeEncode)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace srl::runtime::encode

BENCHMARK_MAIN();
