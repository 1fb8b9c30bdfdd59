#include "runtime/encode/nn_train.h"

#include <chrono>
#include <cmath>
#include <limits>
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

// The whole training set in the network's scalar type. Row-major, so that gathering a
// minibatch copies contiguous samples.
template <typename S>
using RowMajorMat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

template <typename S>
struct Samples {
  RowMajorMat<S> input, actions, target;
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
  samples.input = data.obs.cast<S>();
  samples.target = dynamics ? RowMajorMat<S>(data.next_obs.cast<S>()) : samples.input;
  if (dynamics) samples.actions = data.actions.cast<S>();
  samples.weights = NormalisedWeights(data.weights, n).cast<S>();
  return samples;
}

template <typename S>
Mat<S> GatherRows(const RowMajorMat<S>& source, const std::vector<Eigen::Index>& rows) {
  RowMajorMat<S> gathered(static_cast<Eigen::Index>(rows.size()), source.cols());
  for (size_t k = 0; k < rows.size(); ++k) gathered.row(k) = source.row(rows[k]);
  return gathered;
}

template <typename S>
Batch<S> Gather(const NetworkModel<S>& model, const Samples<S>& samples,
                const std::vector<Eigen::Index>& rows) {
  Batch<S> batch;
  batch.input = GatherRows(samples.input, rows);
  batch.target = GatherRows(samples.target, rows);
  if (model.action_size() > 0) batch.actions = GatherRows(samples.actions, rows);
  batch.weights = samples.weights(rows);
  return batch;
}

template <typename S>
void DrawBatchNoise(const NetworkModel<S>& model, double corruption, Rng& rng, Batch<S>& batch) {
  const Eigen::Index rows = batch.input.rows();
  if (model.corrupts_input() && corruption > 0.0) {
    // Drawn in storage (column-major) order: sequential writes.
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

// Runs one epoch of minibatch steps; returns the weighted mean training loss.
template <typename S>
double RunEpoch(const NetworkModel<S>& model, const Samples<S>& samples,
                const std::vector<Eigen::Index>& train_rows, const TrainOptions& options,
                double corruption, const std::string& stage, int epoch, Rng& rng, Adam<S>& adam,
                Vec<S>& params) {
  const std::vector<Eigen::Index> order = RandomPermutation(train_rows.size(), rng);
  const Eigen::Index n = static_cast<Eigen::Index>(order.size());
  Vec<S> gradient(params.size());
  double loss_sum = 0.0;
  std::vector<Eigen::Index> rows;
  for (Eigen::Index start = 0; start < n; start += options.batch_size) {
    const Eigen::Index end = std::min<Eigen::Index>(n, start + options.batch_size);
    rows.clear();
    for (Eigen::Index k = start; k < end; ++k) rows.push_back(train_rows[order[k]]);
    Batch<S> batch = Gather(model, samples, rows);
    DrawBatchNoise(model, corruption, rng, batch);
    gradient.setZero();
    const double loss = model.Loss(params, batch, &gradient);
    if (!std::isfinite(loss) || !gradient.allFinite()) {
      throw NumericalError(stage, "training loss or gradient is not finite at epoch " +
                                      std::to_string(epoch) + " (minibatch starting at " +
                                      std::to_string(start) + ", loss " + std::to_string(loss) +
                                      ")");
    }
    adam.Step(gradient, params);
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
  Batch<S> scored = Gather(model, samples, held_out > 0 ? validation_rows : train_rows);
  DrawBatchNoise(model, 0.0, rng, scored);

  AdamOptions adam_options;
  adam_options.learning_rate = options.learning_rate;
  Adam<S> adam(params.size(), adam_options);
  TrainSummary summary;
  double best_loss = std::numeric_limits<double>::infinity();
  Vec<S> best_params = params;
  int since_best = 0;
  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    summary.training_loss =
        RunEpoch(model, samples, train_rows, options, corruption, stage, epoch, rng, adam, params);
    summary.epochs_run = epoch;
    const double loss = model.Loss(params, scored, nullptr);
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
  summary.validation_loss = model.Loss(params, scored, nullptr);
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
