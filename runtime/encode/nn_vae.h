// Variational autoencoder with a Gaussian decoder, optionally with a linear latent transition
// (paper II-A.2, II-A.3 and eq. 7). Loss = -ELBO with one reparameterised sample.
#pragma once

#include <optional>
#include <vector>

#include "runtime/encode/nn_activation.h"
#include "runtime/encode/nn_model.h"

namespace srl::runtime::encode {

/// How the decoder's variance depends on the code.
/// Floors that keep the ELBO bounded (docs/encoders.md, "Floors"): the per-output decoder
/// sigma of kHead is at least kMinDecoderSigma (data in [0, 1]: 1 % of full scale; without it
/// a pixel that is always dark drives its sigma to 0 and the likelihood to infinity), and the
/// encoder's sigma at least kMinEncoderSigma. Both are hard clamps with zero gradient below:
/// above them the network computes exactly what it did without.
inline constexpr double kMinDecoderSigma = 0.01;
inline constexpr double kMinEncoderSigma = 1e-4;

enum class DecoderVariance {
  kHead,      // log sigma^2 = W3 h + b3, one value per output (paper eq. 3)
  kConstant,  // one learned log sigma^2 shared by every output, independent of z
  kFixed,     // a fixed sigma, not learned
};

/// KL(N(mu, diag sigma^2) || N(0, I)) of each row: 0.5 sum (mu^2 + sigma^2 - log sigma^2 - 1).
template <typename S>
Vec<S> KlToStandardNormal(const Mat<S>& mu, const Mat<S>& sigma);

/// Encoder: ReLU hidden layers, mean head (identity) and standard-deviation head through the
/// square transfer (sigma = a^2). Decoder: ReLU hidden layers (the encoder's sizes reversed),
/// mean head (identity) and log-variance per `variance`.
template <typename S>
class VaeNetwork final : public NetworkModel<S> {
 public:
  VaeNetwork(int input_size, const std::vector<int>& hidden, int latent, int action_size,
             DecoderVariance variance = DecoderVariance::kHead, double fixed_sigma = 1.0);

  /// Per-sample weighted means over a batch (one sample of z per row from batch.noise).
  struct ElboTerms {
    double log_likelihood = 0.0;  // E_q[log p(target | z)], one-sample estimate
    double kl = 0.0;              // KL(q(z | x) || N(0, I)), analytic
    double elbo() const { return log_likelihood - kl; }
  };

  const ParameterLayout& layout() const override { return layout_; }
  int input_size() const override { return input_size_; }
  int latent_size() const override { return latent_; }
  int action_size() const override { return action_size_; }
  bool corrupts_input() const override { return false; }
  bool samples_latent() const override { return true; }
  Vec<S> InitialParameters(Rng& rng) const override;
  std::unique_ptr<NetworkWorkspace> MakeWorkspace() const override;
  using NetworkModel<S>::Loss;
  double Loss(const Vec<S>& params, const Batch<S>& batch, Vec<S>* gradient,
              NetworkWorkspace& workspace, GradientSink* sink) const override;
  Mat<S> Encode(const Vec<S>& params, const Mat<S>& input) const override;
  Mat<S> Decode(const Vec<S>& params, const Mat<S>& input, const Mat<S>& actions) const override;
  ElboTerms Elbo(const Vec<S>& params, const Batch<S>& batch) const;
  /// The encoder's standard deviations sigma_enc(x), one row per input.
  Mat<S> EncodeSigma(const Vec<S>& params, const Mat<S>& input) const;

 private:
  // One pass's activations and the gradients by them; every buffer keeps its size between
  // batches of the same size. grad_*_out[i] is d loss / d (output of hidden layer i).
  struct Trace final : NetworkWorkspace {
    std::vector<Mat<S>> encoder_pre, encoder_out;
    Mat<S> mu, sigma_pre, sigma, z, dynamics_in, code;
    std::vector<Mat<S>> decoder_pre, decoder_out;
    Mat<S> mean, log_variance;      // log_variance: rows x D for kHead, 1 x 1 otherwise
    Vec<S> scale, nll;              // w_i / rows; -log p(target_i | z_i)
    RowVec<S> residual, precision;  // one row of mean - target and of e^-lv
    Mat<S> grad_mean, grad_log_variance, grad_code, grad_dynamics_in, grad_z;
    Mat<S> grad_mu, grad_sigma, grad_sigma_pre;
    std::vector<Mat<S>> grad_encoder_out, grad_decoder_out;
  };
  static Trace& TraceOf(NetworkWorkspace& workspace);
  void Forward(const Vec<S>& params, const Mat<S>& input, const Mat<S>& actions,
               const Mat<S>& noise, Trace& trace) const;
  // Per-sample -log N(target; mean, sigma^2) into trace.nll; with `with_gradient`, also its
  // derivatives by mean and log-variance, weighted by trace.scale, into trace.grad_*.
  void OutputLayer(const Mat<S>& target, bool with_gradient, Trace& trace) const;
  void DecoderBackward(const Vec<S>& params, Trace& trace, Vec<S>& gradient,
                       GradientSink* sink) const;
  void EncoderBackward(const Vec<S>& params, const Mat<S>& input, Trace& trace, Vec<S>& gradient,
                       GradientSink* sink) const;

  int input_size_;
  int latent_;
  int action_size_;
  DecoderVariance variance_;
  double fixed_log_variance_;
  ParameterLayout layout_;
  std::vector<DenseBlock> encoder_;
  DenseBlock mu_head_, sigma_head_;
  std::optional<DenseBlock> dynamics_;
  std::vector<DenseBlock> decoder_;
  DenseBlock mean_head_;
  std::optional<DenseBlock> log_variance_head_;
  Eigen::Index log_variance_offset_ = -1;  // the shared scalar for kConstant
};

}  // namespace srl::runtime::encode
