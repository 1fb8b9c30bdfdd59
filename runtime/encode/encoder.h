// Encoders: observation batches -> feature batches, refit on new transitions. Raw pixels, PCA,
// denoising autoencoder and variational autoencoder, the last two optionally with a linear
// latent transition. One sample per row everywhere; features are the encoder's mean.
#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "runtime/core/enum_names.h"
#include "runtime/core/random.h"
#include "runtime/encode/nn_serialize.h"  // WeightFileError

namespace srl::runtime::encode {

enum class EncoderKind { kRaw, kPca, kDae, kVae };
constexpr std::array<Spelling<EncoderKind>, 4> Spellings(EncoderKind) {
  return {{{EncoderKind::kRaw, "raw"},
           {EncoderKind::kPca, "pca"},
           {EncoderKind::kDae, "dae"},
           {EncoderKind::kVae, "vae"}}};
}
/// kLinear: z_{t+1} = [z_t, a_t] W + b between encoder and decoder; trained on x_{t+1}.
enum class LatentDynamics { kNone, kLinear };
constexpr std::array<Spelling<LatentDynamics>, 2> Spellings(LatentDynamics) {
  return {{{LatentDynamics::kNone, "none"}, {LatentDynamics::kLinear, "linear"}}};
}
/// The VAE decoder's sigma: a head of the network (paper eq. 3), or one learned constant
/// shared by every output (independent of z; the tactile network).
enum class DecoderSigma { kLearned, kConstant };
constexpr std::array<Spelling<DecoderSigma>, 2> Spellings(DecoderSigma) {
  return {{{DecoderSigma::kLearned, "learned"}, {DecoderSigma::kConstant, "constant"}}};
}

std::string_view ToString(EncoderKind kind);
std::string_view ToString(LatentDynamics dynamics);
std::string_view ToString(DecoderSigma sigma);
std::optional<EncoderKind> ParseEncoderKind(std::string_view text);
std::optional<LatentDynamics> ParseLatentDynamics(std::string_view text);
std::optional<DecoderSigma> ParseDecoderSigma(std::string_view text);

/// Training transitions, one per row. actions and next_obs are needed only with dynamics.
struct TransitionData {
  Eigen::MatrixXd obs;
  Eigen::MatrixXd actions;
  Eigen::MatrixXd next_obs;
  Eigen::VectorXd weights;  // per-sample loss weights; empty = all 1
};

struct TrainOptions {
  double learning_rate = 1e-3;  // Adam step size
  int epochs = 100;
  int batch_size = 100;
  double validation_fraction = 0.1;  // held out for early stopping and the summary's errors
  int patience = 10;  // epochs without a better held-out loss before stopping; 0 = never
  /// Networks: start every training from the encoder's initial weights (the language's
  /// retrain_from = scratch) instead of the weights the last training left.
  bool from_scratch = false;
};

struct TrainSummary {
  int epochs_run = 0;
  double training_loss = 0.0;         // last epoch, mean over its minibatches (weighted)
  double validation_loss = 0.0;       // of the kept weights (the best epoch); training set if none
  double reconstruction_error = 0.0;  // MSE per entry of the decoder mean on held-out rows
  double seconds = 0.0;
  bool stopped_early = false;
  int best_epoch = 0;  // the epoch whose weights were kept
};

/// An encoder's settings. The language's blocks and their defaults per kind are PcaKeys,
/// DaeKeys and VaeKeys (encoder_keys.h), which fill this; input_size and action_size come from
/// the connected sensor and world.
struct EncoderConfig {
  EncoderKind kind = EncoderKind::kVae;
  int input_size = 800;
  int action_size = 1;  // read only with dynamics
  /// Hidden widths of the encoder (the decoder mirrors them). Empty = the kind's language
  /// default (DaeKeys, VaeKeys).
  std::vector<int> hidden;
  int latent = 5;           // d' of the autoencoders
  int components = 5;       // PCA
  double corruption = 0.2;  // DAE: probability that an input entry is set to 0
  LatentDynamics dynamics = LatentDynamics::kNone;
  DecoderSigma decoder_sigma = DecoderSigma::kLearned;
  TrainOptions training;

  /// The hidden widths actually used (the defaults filled in).
  std::vector<int> HiddenSizes() const;
  /// Sizes and ranges; @throws std::invalid_argument naming the field.
  void Validate() const;
};

/// The interface between sensors and the learner.
class Encoder {
 public:
  virtual ~Encoder() = default;
  virtual EncoderKind kind() const = 0;
  virtual const EncoderConfig& config() const = 0;
  virtual int input_size() const = 0;
  virtual int feature_size() const = 0;
  /// Whether Train reads actions and next_obs (latent dynamics).
  virtual bool uses_transitions() const = 0;
  /// Features of each observation row: the encoder's mean.
  virtual Eigen::MatrixXd Encode(const Eigen::MatrixXd& obs) const = 0;
  /// The decoder's mean for the encoder's mean of each row (for pictures). With latent
  /// dynamics this skips the transition layer's action input (a = 0): use Predict instead.
  virtual Eigen::MatrixXd Reconstruct(const Eigen::MatrixXd& obs) const = 0;
  /// Prediction of x_{t+1} from x_t and a_t with latent dynamics; Reconstruct otherwise.
  virtual Eigen::MatrixXd Predict(const Eigen::MatrixXd& obs,
                                  const Eigen::MatrixXd& actions) const = 0;
  /// Fits to `data`, starting from the current weights (the initial ones with
  /// options.from_scratch). Draws the validation split, minibatch
  /// order, corruption masks and reparameterisation noise from `rng`, in that order.
  /// @throws NumericalError("encode.<kind>", ...) naming the epoch when the loss or weights
  ///         stop being finite; std::invalid_argument on wrong sizes.
  virtual TrainSummary Train(const TransitionData& data, const TrainOptions& options, Rng& rng) = 0;
  virtual std::unique_ptr<Encoder> Clone() const = 0;
  /// Writes the weights atomically (temporary file, then rename).
  virtual void Save(const std::filesystem::path& path) const = 0;
  /// Replaces the weights by those in `path`.
  /// @throws WeightFileError when the file is missing, corrupt, truncated or was written by an
  ///         encoder of another kind or shape.
  virtual void Load(const std::filesystem::path& path) = 0;
};

/// A new encoder with initial weights drawn from `init`. @throws std::invalid_argument.
std::unique_ptr<Encoder> MakeEncoder(const EncoderConfig& config, Rng& init);

}  // namespace srl::runtime::encode
