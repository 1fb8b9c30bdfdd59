#include "runtime/encode/encoder.h"

#include <array>
#include <stdexcept>
#include <string>
#include <utility>

#include "runtime/encode/encoder_keys.h"
#include "runtime/encode/encoder_kinds.h"

namespace srl::runtime::encode {
namespace {

void Require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument("encode: " + message);
}

}  // namespace

std::string_view ToString(EncoderKind kind) { return EnumName(kind); }
std::string_view ToString(LatentDynamics dynamics) { return EnumName(dynamics); }
std::string_view ToString(DecoderSigma sigma) { return EnumName(sigma); }
std::optional<EncoderKind> ParseEncoderKind(std::string_view text) {
  return EnumFromName<EncoderKind>(text);
}
std::optional<LatentDynamics> ParseLatentDynamics(std::string_view text) {
  return EnumFromName<LatentDynamics>(text);
}
std::optional<DecoderSigma> ParseDecoderSigma(std::string_view text) {
  return EnumFromName<DecoderSigma>(text);
}

std::vector<int> EncoderConfig::HiddenSizes() const {
  if (!hidden.empty()) return hidden;
  if (kind == EncoderKind::kDae) return DaeKeys{}.hidden;
  if (kind == EncoderKind::kVae) return VaeKeys{}.hidden;
  return {};
}

void EncoderConfig::Validate() const {
  Require(input_size > 0, "input_size must be positive");
  for (int width : hidden) Require(width > 0, "hidden sizes must be positive");
  Require(latent > 0, "latent must be positive");
  Require(components > 0 && components <= input_size,
          "components must be in [1, input_size = " + std::to_string(input_size) + "]");
  Require(corruption >= 0.0 && corruption < 1.0, "corruption must be in [0, 1)");
  const bool network = kind == EncoderKind::kDae || kind == EncoderKind::kVae;
  Require(dynamics == LatentDynamics::kNone || network,
          "latent dynamics need a dae or vae encoder");
  Require(dynamics == LatentDynamics::kNone || action_size > 0,
          "latent dynamics need action_size > 0");
  Require(training.epochs >= 0, "epochs must be >= 0");
  Require(training.batch_size > 0, "batch_size must be positive");
  Require(training.learning_rate > 0.0, "learning_rate must be positive");
  Require(training.validation_fraction >= 0.0 && training.validation_fraction < 1.0,
          "validation must be in [0, 1)");
  Require(training.patience >= 0, "patience must be >= 0");
}

Eigen::MatrixXd ShapeRecord(const EncoderConfig& config) {
  const std::vector<int> hidden = config.HiddenSizes();
  const bool dynamics = config.dynamics == LatentDynamics::kLinear;
  Eigen::VectorXd record(6 + hidden.size());
  record << static_cast<double>(config.kind), config.input_size,
      config.kind == EncoderKind::kPca ? config.components : config.latent,
      dynamics ? config.action_size : 0, static_cast<double>(config.dynamics),
      static_cast<double>(config.decoder_sigma);
  for (size_t i = 0; i < hidden.size(); ++i) record[6 + i] = hidden[i];
  return record;
}

void CheckWeightFile(const WeightFile& file, const EncoderConfig& config) {
  if (file.kind != ToString(config.kind)) {
    throw WeightFileError("weight file holds a '" + file.kind + "' encoder, expected '" +
                          std::string(ToString(config.kind)) + "'");
  }
  const Eigen::MatrixXd& shape = file.Get("shape");
  if (shape.rows() != ShapeRecord(config).rows() || shape != ShapeRecord(config)) {
    throw WeightFileError("weight file of a '" + file.kind +
                          "' encoder with other sizes, dynamics or decoder sigma");
  }
}

void CheckObservations(const Eigen::MatrixXd& obs, int input_size, std::string_view stage) {
  if (obs.cols() != input_size) {
    throw std::invalid_argument(std::string(stage) + ": observations have " +
                                std::to_string(obs.cols()) + " columns, expected " +
                                std::to_string(input_size));
  }
}

std::unique_ptr<Encoder> MakeEncoder(const EncoderConfig& config, Rng& init) {
  config.Validate();
  switch (config.kind) {
    case EncoderKind::kRaw:
      return MakeRawEncoder(config);
    case EncoderKind::kPca:
      return MakePcaEncoder(config);
    case EncoderKind::kDae:
    case EncoderKind::kVae:
      return MakeNetworkEncoder(config, init);
  }
  throw std::logic_error("encode: unknown encoder kind");
}

}  // namespace srl::runtime::encode
