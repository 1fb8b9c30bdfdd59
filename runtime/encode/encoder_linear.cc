// The encoders without a network: raw observations and principal components.
#include <Eigen/Eigenvalues>
#include <chrono>

#include "runtime/core/errors.h"
#include "runtime/encode/encoder_kinds.h"
#include "runtime/encode/nn_train.h"

namespace srl::runtime::encode {
namespace {

class RawEncoder final : public Encoder {
 public:
  explicit RawEncoder(const EncoderConfig& config) : config_(config) {}
  EncoderKind kind() const override { return EncoderKind::kRaw; }
  const EncoderConfig& config() const override { return config_; }
  int input_size() const override { return config_.input_size; }
  int feature_size() const override { return config_.input_size; }
  bool uses_transitions() const override { return false; }
  Eigen::MatrixXd Encode(const Eigen::MatrixXd& obs) const override {
    CheckObservations(obs, config_.input_size, "encode.raw");
    return obs;
  }
  Eigen::MatrixXd Reconstruct(const Eigen::MatrixXd& obs) const override { return Encode(obs); }
  Eigen::MatrixXd Predict(const Eigen::MatrixXd& obs, const Eigen::MatrixXd&) const override {
    return Encode(obs);
  }
  TrainSummary Train(const TransitionData& data, const TrainOptions&, Rng&) override {
    CheckObservations(data.obs, config_.input_size, "encode.raw");
    return TrainSummary{};
  }
  std::unique_ptr<Encoder> Clone() const override { return std::make_unique<RawEncoder>(*this); }
  void Save(const std::filesystem::path& path) const override {
    WeightFile file;
    file.kind = "raw";
    file.Add("shape", ShapeRecord(config_));
    SaveWeightFile(file, path);
  }
  void Load(const std::filesystem::path& path) override {
    CheckWeightFile(LoadWeightFile(path), config_);
  }

 private:
  EncoderConfig config_;
};

// Features (x - mean) V with V the top `components` eigenvectors of the weighted covariance.
class PcaEncoder final : public Encoder {
 public:
  explicit PcaEncoder(const EncoderConfig& config)
      : config_(config),
        mean_(Eigen::RowVectorXd::Zero(config.input_size)),
        basis_(Eigen::MatrixXd::Identity(config.input_size, config.components)) {}
  EncoderKind kind() const override { return EncoderKind::kPca; }
  const EncoderConfig& config() const override { return config_; }
  int input_size() const override { return config_.input_size; }
  int feature_size() const override { return config_.components; }
  bool uses_transitions() const override { return false; }
  Eigen::MatrixXd Encode(const Eigen::MatrixXd& obs) const override {
    CheckObservations(obs, config_.input_size, "encode.pca");
    return (obs.rowwise() - mean_) * basis_;
  }
  Eigen::MatrixXd Reconstruct(const Eigen::MatrixXd& obs) const override {
    return (Encode(obs) * basis_.transpose()).rowwise() + mean_;
  }
  Eigen::MatrixXd Predict(const Eigen::MatrixXd& obs, const Eigen::MatrixXd&) const override {
    return Reconstruct(obs);
  }
  TrainSummary Train(const TransitionData& data, const TrainOptions& options, Rng&) override;
  std::unique_ptr<Encoder> Clone() const override { return std::make_unique<PcaEncoder>(*this); }
  void Save(const std::filesystem::path& path) const override {
    WeightFile file;
    file.kind = "pca";
    file.Add("shape", ShapeRecord(config_));
    file.Add("mean", mean_);
    file.Add("basis", basis_);
    SaveWeightFile(file, path);
  }
  void Load(const std::filesystem::path& path) override {
    const WeightFile file = LoadWeightFile(path);
    CheckWeightFile(file, config_);
    const Eigen::MatrixXd& mean = file.Get("mean");
    const Eigen::MatrixXd& basis = file.Get("basis");
    if (mean.rows() != 1 || mean.cols() != config_.input_size ||
        basis.rows() != config_.input_size || basis.cols() != config_.components) {
      throw WeightFileError(path.string() + ": PCA arrays have the wrong shape");
    }
    mean_ = mean;
    basis_ = basis;
  }

 private:
  EncoderConfig config_;
  Eigen::RowVectorXd mean_;
  Eigen::MatrixXd basis_;  // input_size x components, orthonormal columns
};

TrainSummary PcaEncoder::Train(const TransitionData& data, const TrainOptions&, Rng&) {
  const auto start = std::chrono::steady_clock::now();
  CheckObservations(data.obs, config_.input_size, "encode.pca");
  const Eigen::Index n = data.obs.rows();
  if (n < 2) throw std::invalid_argument("encode.pca: need at least 2 observations");
  if (!data.obs.allFinite()) throw NumericalError("encode.pca", "observations are not finite");
  const Eigen::VectorXd weights = NormalisedWeights(data.weights, n);
  mean_ = (weights.transpose() * data.obs) / static_cast<double>(n);
  const Eigen::MatrixXd centred = data.obs.rowwise() - mean_;
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(config_.input_size, config_.input_size);
  covariance.selfadjointView<Eigen::Lower>().rankUpdate(
      centred.transpose() * weights.cwiseSqrt().asDiagonal(), 1.0 / static_cast<double>(n));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance);
  if (solver.info() != Eigen::Success) {
    throw NumericalError("encode.pca", "eigendecomposition of the covariance did not converge");
  }
  // Eigenvalues ascend: the last columns span the leading components.
  const int k = config_.components;
  basis_ = solver.eigenvectors().rightCols(k).rowwise().reverse();
  for (int j = 0; j < k; ++j) {
    // Sign convention: the entry of largest magnitude is positive.
    Eigen::Index largest = 0;
    basis_.col(j).cwiseAbs().maxCoeff(&largest);
    if (basis_(largest, j) < 0.0) basis_.col(j) *= -1.0;
  }
  TrainSummary summary;
  summary.epochs_run = 1;
  summary.best_epoch = 1;
  summary.reconstruction_error =
      (Reconstruct(data.obs) - data.obs).squaredNorm() / static_cast<double>(data.obs.size());
  summary.training_loss = summary.validation_loss = summary.reconstruction_error;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace

std::unique_ptr<Encoder> MakeRawEncoder(const EncoderConfig& config) {
  return std::make_unique<RawEncoder>(config);
}

std::unique_ptr<Encoder> MakePcaEncoder(const EncoderConfig& config) {
  return std::make_unique<PcaEncoder>(config);
}

}  // namespace srl::runtime::encode
