// encoder raw, pca, dae and vae.
#include <algorithm>
#include <numeric>

#include "runtime/encode/encoder_keys.h"
#include "runtime/kinds/kind_tables.h"

namespace srl::runtime::kinds {
namespace {

lang::FieldSchema InputKey() { return ReferenceKey("input", "the sensor it encodes", {"sensor"}); }

// The settings of a network encoder: its own keys and the shared training keys.
template <typename Keys>
EncoderSetup NetworkSetup(const Keys& keys, encode::EncoderKind kind) {
  EncoderSetup setup;
  encode::EncoderConfig& c = setup.config;
  c.kind = kind;
  c.hidden = keys.hidden;
  c.latent = keys.latent;
  c.dynamics = keys.dynamics;
  c.training = keys.training.options;
  c.training.from_scratch = keys.training.retrain_from == encode::RetrainFrom::kScratch;
  setup.schedule = keys.training.schedule;
  setup.shared = keys.training.shared;
  return setup;
}

// Finishes `setup` for a block whose input has `input_size` values.
EncoderSetup Checked(const lang::ComponentSpec& encoder, EncoderSetup setup, int input_size,
                     int action_size) {
  setup.config.input_size = input_size;
  setup.config.action_size = action_size;
  try {
    setup.config.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(encoder.keyword + " '" + encoder.name + "': " + e.what());
  }
  return setup;
}

template <typename Keys>
double NetworkMacs(const lang::ComponentSpec& encoder, double input_size) {
  const Keys keys = ReadConfig<Keys>(encoder);
  const double width = std::accumulate(keys.hidden.begin(), keys.hidden.end(), 0.0);
  return keys.training.options.epochs * input_size * std::max(width, 1.0);
}

KindEntry Raw() {
  KindEntry e;
  e.keyword = "encoder";
  e.type = "raw";
  e.doc = "The sensor output itself, unchanged.";
  e.fields = {InputKey()};
  e.feature_size = [](const lang::ComponentSpec&, int observation) { return observation; };
  e.make_encoder = [](const lang::ComponentSpec&, int, int) -> std::optional<EncoderSetup> {
    return std::nullopt;
  };
  e.training_macs = [](const lang::ComponentSpec&, double) { return 0.0; };
  return e;
}

KindEntry Pca() {
  KindEntry e;
  e.keyword = "encoder";
  e.type = "pca";
  e.doc = "Truncated PCA of the sensor output.";
  e.fields = KeysOf<encode::PcaKeys>({InputKey()});
  e.size_key = "components";
  e.feature_size = [](const lang::ComponentSpec& encoder, int) {
    return ReadConfig<encode::PcaKeys>(encoder).components;
  };
  e.make_encoder = [](const lang::ComponentSpec& encoder, int input_size,
                      int action_size) -> std::optional<EncoderSetup> {
    EncoderSetup setup;
    setup.config.kind = encode::EncoderKind::kPca;
    setup.config.components = ReadConfig<encode::PcaKeys>(encoder).components;
    return Checked(encoder, std::move(setup), input_size, action_size);
  };
  e.training_macs = [](const lang::ComponentSpec&, double) { return 0.0; };
  return e;
}

KindEntry Dae() {
  KindEntry e;
  e.keyword = "encoder";
  e.type = "dae";
  e.doc = "Denoising autoencoder with tied weights.";
  e.fields = KeysOf<encode::DaeKeys>({InputKey()});
  e.size_key = "latent";
  e.feature_size = [](const lang::ComponentSpec& encoder, int) {
    return ReadConfig<encode::DaeKeys>(encoder).latent;
  };
  e.make_encoder = [](const lang::ComponentSpec& encoder, int input_size,
                      int action_size) -> std::optional<EncoderSetup> {
    const auto keys = ReadConfig<encode::DaeKeys>(encoder);
    EncoderSetup setup = NetworkSetup(keys, encode::EncoderKind::kDae);
    setup.config.corruption = keys.corruption;
    return Checked(encoder, std::move(setup), input_size, action_size);
  };
  e.training_macs = NetworkMacs<encode::DaeKeys>;
  return e;
}

KindEntry Vae() {
  KindEntry e;
  e.keyword = "encoder";
  e.type = "vae";
  e.doc = "Variational autoencoder; the encoder mean is the state.";
  e.fields = KeysOf<encode::VaeKeys>({InputKey()});
  e.size_key = "latent";
  e.feature_size = [](const lang::ComponentSpec& encoder, int) {
    return ReadConfig<encode::VaeKeys>(encoder).latent;
  };
  e.make_encoder = [](const lang::ComponentSpec& encoder, int input_size,
                      int action_size) -> std::optional<EncoderSetup> {
    const auto keys = ReadConfig<encode::VaeKeys>(encoder);
    EncoderSetup setup = NetworkSetup(keys, encode::EncoderKind::kVae);
    setup.config.decoder_sigma = keys.decoder_sigma;
    return Checked(encoder, std::move(setup), input_size, action_size);
  };
  e.training_macs = NetworkMacs<encode::VaeKeys>;
  return e;
}

}  // namespace

void AddEncoderKinds(std::vector<KindEntry>& entries) {
  entries.push_back(Raw());
  entries.push_back(Pca());
  entries.push_back(Dae());
  entries.push_back(Vae());
}

}  // namespace srl::runtime::kinds
