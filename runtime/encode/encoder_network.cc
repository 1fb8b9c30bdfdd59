// The autoencoders behind the Encoder interface: float32 weights, trained by TrainNetwork.
#include <memory>
#include <string>

#include "runtime/encode/encoder_kinds.h"
#include "runtime/encode/nn_dae.h"
#include "runtime/encode/nn_train.h"
#include "runtime/encode/nn_vae.h"

namespace srl::runtime::encode {
namespace {

using Scalar = float;

std::unique_ptr<NetworkModel<Scalar>> MakeModel(const EncoderConfig& config) {
  const int actions = config.dynamics == LatentDynamics::kLinear ? config.action_size : 0;
  if (config.kind == EncoderKind::kDae) {
    return std::make_unique<DaeNetwork<Scalar>>(config.input_size, config.HiddenSizes(),
                                                config.latent, actions);
  }
  DecoderVariance variance = DecoderVariance::kHead;
  if (config.decoder_sigma == DecoderSigma::kConstant) variance = DecoderVariance::kConstant;
  return std::make_unique<VaeNetwork<Scalar>>(config.input_size, config.HiddenSizes(),
                                              config.latent, actions, variance);
}

class NetworkEncoder final : public Encoder {
 public:
  NetworkEncoder(const EncoderConfig& config, Rng& init)
      : config_(config),
        model_(MakeModel(config)),
        initial_params_(model_->InitialParameters(init)),
        params_(initial_params_) {}
  NetworkEncoder(const NetworkEncoder& other)
      : config_(other.config_),
        model_(MakeModel(other.config_)),
        initial_params_(other.initial_params_),
        params_(other.params_) {}

  EncoderKind kind() const override { return config_.kind; }
  const EncoderConfig& config() const override { return config_; }
  int input_size() const override { return config_.input_size; }
  int feature_size() const override { return config_.latent; }
  bool uses_transitions() const override { return model_->action_size() > 0; }

  Eigen::MatrixXd Encode(const Eigen::MatrixXd& obs) const override {
    CheckObservations(obs, config_.input_size, stage());
    return ToColumns(model_->Encode(params_, ToRows<Scalar>(obs)));
  }
  Eigen::MatrixXd Reconstruct(const Eigen::MatrixXd& obs) const override {
    CheckObservations(obs, config_.input_size, stage());
    const Mat<Scalar> actions = Mat<Scalar>::Zero(obs.rows(), model_->action_size());
    return ToColumns(model_->Decode(params_, ToRows<Scalar>(obs), actions));
  }
  Eigen::MatrixXd Predict(const Eigen::MatrixXd& obs,
                          const Eigen::MatrixXd& actions) const override {
    if (!uses_transitions()) return Reconstruct(obs);
    CheckObservations(obs, config_.input_size, stage());
    return ToColumns(model_->Decode(params_, ToRows<Scalar>(obs), ToRows<Scalar>(actions)));
  }
  TrainSummary Train(const TransitionData& data, const TrainOptions& options, Rng& rng) override {
    if (options.from_scratch) params_ = initial_params_;
    return TrainNetwork(*model_, data, options, config_.corruption, stage(), rng, params_);
  }
  std::unique_ptr<Encoder> Clone() const override {
    return std::make_unique<NetworkEncoder>(*this);
  }
  void Save(const std::filesystem::path& path) const override {
    WeightFile file;
    file.kind = std::string(ToString(config_.kind));
    file.Add("shape", ShapeRecord(config_));
    file.Add("parameters", params_.cast<double>());
    SaveWeightFile(file, path);
  }
  void Load(const std::filesystem::path& path) override {
    const WeightFile file = LoadWeightFile(path);
    CheckWeightFile(file, config_);
    const Eigen::MatrixXd& params = file.Get("parameters");
    if (params.cols() != 1 || params.rows() != params_.size()) {
      throw WeightFileError(path.string() + ": " + std::to_string(params.size()) +
                            " parameters, expected " + std::to_string(params_.size()));
    }
    params_ = params.col(0).cast<Scalar>();
  }

 private:
  std::string stage() const { return "encode." + std::string(ToString(config_.kind)); }

  EncoderConfig config_;
  std::unique_ptr<NetworkModel<Scalar>> model_;
  Vec<Scalar> initial_params_;  // drawn once from the init stream; from_scratch returns here
  Vec<Scalar> params_;
};

}  // namespace

std::unique_ptr<Encoder> MakeNetworkEncoder(const EncoderConfig& config, Rng& init) {
  return std::make_unique<NetworkEncoder>(config, init);
}

}  // namespace srl::runtime::encode
