#include "runtime/encode/nn_train.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "runtime/core/errors.h"

namespace srl::runtime::encode {

std::vector<Eigen::Index> RandomPermutation(Eigen::Index n, Rng& rng) {
  std::vector<Eigen::Index> order(n);
  for (Eigen::Index i = 0; i < n; ++i) order[i] = i;
  for (Eigen::Index i = n - 1; i > 0; --i) std::swap(order[i], order[UniformInt(rng, 0, i)]);
  return order;
}

Eigen::VectorXd NormalisedWeights(const Eigen::VectorXd& weights, Eigen::Index n) {
  if (weights.size() == 0) return Eigen::VectorXd::Ones(n);
  if (weights.size() != n) {
    throw std::invalid_argument("encode: " + std::to_string(weights.size()) + " weights for " +
                                std::to_string(n) + " samples");
  }
  if (!weights.allFinite() || weights.minCoeff() < 0.0 || !(weights.sum() > 0.0)) {
    throw std::invalid_argument("encode: sample weights must be finite, >= 0, not all 0");
  }
  return weights * (static_cast<double>(n) / weights.sum());
}

namespace {

// The whole training set in the network's scalar type, one sample per (contiguous) row, so
// that gathering a minibatch copies whole rows. Without dynamics the target is the input and
// `target` stays empty.
template <typename S>
struct Samples {
  Mat<S> input, actions, target;
  Vec<S> weights;
};

template <typename S>
Samples<S> PrepareSamples(const NetworkModel<S>& model, const TransitionData& data) {
  const Eigen::Index n = data.obs.rows();
  const bool dynamics = model.action_size() > 0;
  if (n == 0 || data.obs.cols() != model.input_size()) {
    throw std::invalid_argument("encode: observations must be n > 0 rows x " +
                                std::to_string(model.input_size()));
  }
  if (dynamics && (data.actions.rows() != n || data.actions.cols() != model.action_size() ||
                   data.next_obs.rows() != n || data.next_obs.cols() != model.input_size())) {
    throw std::invalid_argument("encode: latent dynamics need n x " +
                                std::to_string(model.action_size()) + " actions and n x " +
                                std::to_string(model.input_size()) + " next observations");
  }
  Samples<S> samples;
  samples.input = ToRows<S>(data.obs);
  if (dynamics) {
    samples.target = ToRows<S>(data.next_obs);
    samples.actions = ToRows<S>(data.actions);
  }
  samples.weights = NormalisedWeights(data.weights, n).cast<S>();
  return samples;
}

template <typename S>
void GatherRows(const Mat<S>& source, const std::vector<Eigen::Index>& rows, Mat<S>& out) {
  out.resize(static_cast<Eigen::Index>(rows.size()), source.cols());
  for (size_t k = 0; k < rows.size(); ++k) out.row(k) = source.row(rows[k]);
}

// Fills `batch` (reusing its storage) with the samples `rows`.
template <typename S>
void Gather(const NetworkModel<S>& model, const Samples<S>& samples,
            const std::vector<Eigen::Index>& rows, Batch<S>& batch) {
  GatherRows(samples.input, rows, batch.input);
  if (model.action_size() > 0) {
    GatherRows(samples.target, rows, batch.target);
    GatherRows(samples.actions, rows, batch.actions);
  } else {
    batch.target = batch.input;
  }
  batch.weights.resize(static_cast<Eigen::Index>(rows.size()));
  for (size_t k = 0; k < rows.size(); ++k) batch.weights[k] = samples.weights[rows[k]];
}

template <typename S>
void DrawBatchNoise(const NetworkModel<S>& model, double corruption, Rng& rng, Batch<S>& batch) {
  const Eigen::Index rows = batch.input.rows();
  if (model.corrupts_input() && corruption > 0.0) {
    // Drawn in storage (row-major) order: sequential writes.
    batch.mask.resize(rows, model.input_size());
    S* mask = batch.mask.data();
    for (Eigen::Index k = 0; k < batch.mask.size(); ++k) {
      mask[k] = Bernoulli(rng, corruption) ? S(0) : S(1);
    }
  }
  if (model.samples_latent()) {
    batch.noise.resize(rows, model.latent_size());
    for (Eigen::Index i = 0; i < rows; ++i) {
      for (Eigen::Index j = 0; j < batch.noise.cols(); ++j) {
        batch.noise(i, j) = static_cast<S>(Normal(rng, 0.0, 1.0));
      }
    }
  }
}

template <typename S>
double ReconstructionError(const NetworkModel<S>& model, const Vec<S>& params,
                           const Batch<S>& batch) {
  const Mat<S> decoded = model.Decode(params, batch.input, batch.actions);
  return static_cast<double>((decoded - batch.target).squaredNorm()) /
         static_cast<double>(batch.target.size());
}

// What the minibatch steps reuse: a batch and a workspace for full minibatches and for the
// shorter last one (each keeps its size, so nothing is reallocated), and the gradient, which
// Adam leaves zeroed after every step.
template <typename S>
struct StepBuffers {
  StepBuffers(const NetworkModel<S>& model, Eigen::Index parameter_count)
      : full_workspace(model.MakeWorkspace()),
        last_workspace(model.MakeWorkspace()),
        gradient(Vec<S>::Zero(parameter_count)) {}
  Batch<S> full, last;
  std::unique_ptr<NetworkWorkspace> full_workspace, last_workspace;
  Vec<S> gradient;
  std::vector<Eigen::Index> rows;
};

// Takes Adam's step on each block as soon as the backward pass has finished it, while its
// gradient and weights are still in cache: the same update as one Adam::Step after the pass.
template <typename S>
class AdamAsBlocksFinish final : public GradientSink {
 public:
  AdamAsBlocksFinish(Adam<S>& adam, Vec<S>& gradient, Vec<S>& params)
      : adam_(adam), gradient_(gradient), params_(params) {}
  void BlockReady(Eigen::Index offset, Eigen::Index count) override {
    adam_.Update(offset, count, gradient_, params_);
  }

 private:
  Adam<S>& adam_;
  Vec<S>& gradient_;
  Vec<S>& params_;
};

// Runs one epoch of minibatch steps; returns the weighted mean training loss.
template <typename S>
double RunEpoch(const NetworkModel<S>& model, const Samples<S>& samples,
                const std::vector<Eigen::Index>& train_rows, const TrainOptions& options,
                double corruption, const std::string& stage, int epoch, Rng& rng, Adam<S>& adam,
                StepBuffers<S>& buffers, Vec<S>& params) {
  const std::vector<Eigen::Index> order = RandomPermutation(train_rows.size(), rng);
  const Eigen::Index n = static_cast<Eigen::Index>(order.size());
  double loss_sum = 0.0;
  for (Eigen::Index start = 0; start < n; start += options.batch_size) {
    const Eigen::Index end = std::min<Eigen::Index>(n, start + options.batch_size);
    const bool full = end - start == options.batch_size;
    Batch<S>& batch = full ? buffers.full : buffers.last;
    buffers.rows.clear();
    for (Eigen::Index k = start; k < end; ++k) buffers.rows.push_back(train_rows[order[k]]);
    Gather(model, samples, buffers.rows, batch);
    DrawBatchNoise(model, corruption, rng, batch);
    adam.Begin();
    AdamAsBlocksFinish<S> step(adam, buffers.gradient, params);
    const double loss = model.Loss(params, batch, &buffers.gradient,
                                   full ? *buffers.full_workspace : *buffers.last_workspace, &step);
    // Adam reports a gradient that is not finite while it reads it.
    const bool finite_gradient = adam.End();
    if (!std::isfinite(loss) || !finite_gradient) {
      throw NumericalError(stage, "training loss or gradient is not finite at epoch " +
                                      std::to_string(epoch) + " (minibatch starting at " +
                                      std::to_string(start) + ", loss " + std::to_string(loss) +
                                      ")");
    }
    loss_sum += loss * static_cast<double>(end - start);
  }
  if (!params.allFinite()) {
    throw NumericalError(stage, "weights are not finite at epoch " + std::to_string(epoch));
  }
  return loss_sum / static_cast<double>(n);
}

}  // namespace

template <typename S>
TrainSummary TrainNetwork(const NetworkModel<S>& model, const TransitionData& data,
                          const TrainOptions& options, double corruption, const std::string& stage,
                          Rng& rng, Vec<S>& params) {
  const auto start_time = std::chrono::steady_clock::now();
  if (options.epochs < 0 || options.batch_size <= 0 || !(options.learning_rate > 0.0) ||
      !(options.validation_fraction >= 0.0 && options.validation_fraction < 1.0)) {
    throw std::invalid_argument(stage +
                                ": need epochs >= 0, batch_size > 0, learning_rate > 0 "
                                "and 0 <= validation < 1");
  }
  const Samples<S> samples = PrepareSamples(model, data);
  const Eigen::Index n = samples.input.rows();
  const std::vector<Eigen::Index> order = RandomPermutation(n, rng);
  Eigen::Index held_out = static_cast<Eigen::Index>(std::floor(options.validation_fraction * n));
  if (options.validation_fraction > 0.0 && n >= 2)
    held_out = std::clamp<Eigen::Index>(held_out, 1, n - 1);
  const std::vector<Eigen::Index> validation_rows(order.begin(), order.begin() + held_out);
  const std::vector<Eigen::Index> train_rows(order.begin() + held_out, order.end());
  // Scored every epoch with the same noise, so that epochs compare fairly.
  Batch<S> scored;
  Gather(model, samples, held_out > 0 ? validation_rows : train_rows, scored);
  DrawBatchNoise(model, 0.0, rng, scored);
  const std::unique_ptr<NetworkWorkspace> scored_workspace = model.MakeWorkspace();
  StepBuffers<S> buffers(model, params.size());

  AdamOptions adam_options;
  adam_options.learning_rate = options.learning_rate;
  Adam<S> adam(params.size(), adam_options);
  TrainSummary summary;
  double best_loss = std::numeric_limits<double>::infinity();
  Vec<S> best_params = params;
  int since_best = 0;
  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    summary.training_loss = RunEpoch(model, samples, train_rows, options, corruption, stage, epoch,
                                     rng, adam, buffers, params);
    summary.epochs_run = epoch;
    const double loss = model.Loss(params, scored, nullptr, *scored_workspace);
    if (!std::isfinite(loss)) {
      throw NumericalError(stage, "held-out loss is not finite at epoch " + std::to_string(epoch));
    }
    if (loss < best_loss || held_out == 0) {
      best_loss = loss;
      best_params = params;
      summary.best_epoch = epoch;
      since_best = 0;
    } else if (options.patience > 0 && ++since_best >= options.patience) {
      summary.stopped_early = true;
      break;
    }
  }
  params = best_params;
  summary.validation_loss = model.Loss(params, scored, nullptr, *scored_workspace);
  summary.reconstruction_error = ReconstructionError(model, params, scored);
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return summary;
}

template TrainSummary TrainNetwork<float>(const NetworkModel<float>&, const TransitionData&,
                                          const TrainOptions&, double, const std::string&, Rng&,
                                          Vec<float>&);
template TrainSummary TrainNetwork<double>(const NetworkModel<double>&, const TransitionData&,
                                           const TrainOptions&, double, const std::string&, Rng&,
                                           Vec<double>&);

}  // namespace srl::runtime::encode
