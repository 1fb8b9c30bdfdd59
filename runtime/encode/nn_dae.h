// Denoising autoencoder with tied weights, optionally with a linear latent transition
// z_{t+1} = [z_t, a_t] W + b between encoder and decoder (paper II-A.1 and II-A.4).
#pragma once

#include <optional>
#include <vector>

#include "runtime/encode/nn_activation.h"
#include "runtime/encode/nn_model.h"

namespace srl::runtime::encode {

/// Encoder input -> hidden... -> latent with `hidden_activation` on every encoder layer
/// (the code included, as z = s(W^T x + b)); decoder layers use the encoder weights transposed
/// with their own biases, `hidden_activation` inside and `output_activation` at the end.
/// Loss: per-sample mean squared error over the outputs.
template <typename S>
class DaeNetwork final : public NetworkModel<S> {
 public:
  DaeNetwork(int input_size, const std::vector<int>& hidden, int latent, int action_size,
             Activation hidden_activation = Activation::kSigmoid,
             Activation output_activation = Activation::kIdentity);

  const ParameterLayout& layout() const override { return layout_; }
  int input_size() const override { return input_size_; }
  int latent_size() const override { return latent_; }
  int action_size() const override { return action_size_; }
  bool corrupts_input() const override { return true; }
  bool samples_latent() const override { return false; }
  Vec<S> InitialParameters(Rng& rng) const override;
  std::unique_ptr<NetworkWorkspace> MakeWorkspace() const override;
  using NetworkModel<S>::Loss;
  double Loss(const Vec<S>& params, const Batch<S>& batch, Vec<S>* gradient,
              NetworkWorkspace& workspace, GradientSink* sink) const override;
  Mat<S> Encode(const Vec<S>& params, const Mat<S>& input) const override;
  Mat<S> Decode(const Vec<S>& params, const Mat<S>& input, const Mat<S>& actions) const override;

 private:
  // Inputs, pre-activations and outputs of every layer of one forward pass, and the
  // gradients of the backward pass; kept between batches of the same size.
  struct Trace final : NetworkWorkspace {
    Mat<S> corrupted;  // the input times the mask
    std::vector<Mat<S>> encoder_pre, encoder_out;
    Mat<S> dynamics_in, code;  // code: the dynamics layer's output
    std::vector<Mat<S>> decoder_pre, decoder_out;
    // grad_decoder[j]: d loss / d (pre-activation of decoder layer j), then by its input;
    // grad_encoder[i]: the same for encoder layer i's output.
    std::vector<Mat<S>> grad_decoder, grad_encoder;
    Mat<S> grad_dynamics_in, grad_code;
    Vec<S> per_sample;
  };
  static Trace& TraceOf(NetworkWorkspace& workspace);
  void Forward(const Vec<S>& params, const Mat<S>& input, const Mat<S>& actions,
               Trace& trace) const;
  const Mat<S>& DecoderInput(const Trace& trace, size_t layer) const;
  Activation DecoderActivation(size_t layer) const;

  int input_size_;
  int latent_;
  int action_size_;
  Activation hidden_activation_;
  Activation output_activation_;
  ParameterLayout layout_;
  std::vector<DenseBlock> encoder_;
  std::optional<DenseBlock> dynamics_;
  std::vector<TiedBlock> decoder_;
};

}  // namespace srl::runtime::encode
