#include "runtime/encode/nn_dae.h"

#include <stdexcept>

namespace srl::runtime::encode {

template <typename S>
DaeNetwork<S>::DaeNetwork(int input_size, const std::vector<int>& hidden, int latent,
                          int action_size, Activation hidden_activation,
                          Activation output_activation)
    : input_size_(input_size),
      latent_(latent),
      action_size_(action_size),
      hidden_activation_(hidden_activation),
      output_activation_(output_activation) {
  if (input_size <= 0 || latent <= 0 || action_size < 0) {
    throw std::invalid_argument("encode.dae: sizes must be positive");
  }
  std::vector<int> sizes = {input_size};
  sizes.insert(sizes.end(), hidden.begin(), hidden.end());
  sizes.push_back(latent);
  for (size_t i = 0; i + 1 < sizes.size(); ++i) {
    if (sizes[i + 1] <= 0) throw std::invalid_argument("encode.dae: layer sizes must be positive");
    encoder_.push_back(layout_.AddDense(sizes[i], sizes[i + 1]));
  }
  if (action_size > 0) dynamics_ = layout_.AddDense(latent + action_size, latent);
  for (auto it = encoder_.rbegin(); it != encoder_.rend(); ++it) {
    decoder_.push_back(layout_.AddTied(*it));
  }
}

template <typename S>
Activation DaeNetwork<S>::DecoderActivation(size_t layer) const {
  return layer + 1 == decoder_.size() ? output_activation_ : hidden_activation_;
}

template <typename S>
std::unique_ptr<NetworkWorkspace> DaeNetwork<S>::MakeWorkspace() const {
  return std::make_unique<Trace>();
}

template <typename S>
typename DaeNetwork<S>::Trace& DaeNetwork<S>::TraceOf(NetworkWorkspace& workspace) {
  Trace* trace = dynamic_cast<Trace*>(&workspace);
  if (trace == nullptr) throw std::invalid_argument("encode.dae: workspace of another network");
  return *trace;
}

template <typename S>
const Mat<S>& DaeNetwork<S>::DecoderInput(const Trace& trace, size_t layer) const {
  if (layer > 0) return trace.decoder_out[layer - 1];
  return dynamics_ ? trace.code : trace.encoder_out.back();
}

template <typename S>
void DaeNetwork<S>::Forward(const Vec<S>& params, const Mat<S>& input, const Mat<S>& actions,
                            Trace& trace) const {
  const size_t n_enc = encoder_.size();
  trace.encoder_pre.resize(n_enc);
  trace.encoder_out.resize(n_enc);
  for (size_t i = 0; i < n_enc; ++i) {
    const Mat<S>& in = i == 0 ? input : trace.encoder_out[i - 1];
    DenseForward(encoder_[i], params, in, trace.encoder_pre[i]);
    ApplyActivation(hidden_activation_, trace.encoder_pre[i], trace.encoder_out[i]);
  }
  if (dynamics_) {
    if (actions.rows() != input.rows() || actions.cols() != action_size_) {
      throw std::invalid_argument("encode.dae: actions must be rows x " +
                                  std::to_string(action_size_));
    }
    trace.dynamics_in.resize(input.rows(), latent_ + action_size_);
    trace.dynamics_in << trace.encoder_out.back(), actions;
    DenseForward(*dynamics_, params, trace.dynamics_in, trace.code);
  }
  const size_t n_dec = decoder_.size();
  trace.decoder_pre.resize(n_dec);
  trace.decoder_out.resize(n_dec);
  for (size_t j = 0; j < n_dec; ++j) {
    TiedForward(decoder_[j], params, DecoderInput(trace, j), trace.decoder_pre[j]);
    ApplyActivation(DecoderActivation(j), trace.decoder_pre[j], trace.decoder_out[j]);
  }
}

template <typename S>
double DaeNetwork<S>::Loss(const Vec<S>& params, const Batch<S>& batch, Vec<S>* gradient,
                           NetworkWorkspace& workspace, GradientSink* sink) const {
  Trace& t = TraceOf(workspace);
  const bool masked = batch.mask.size() != 0;
  if (masked) t.corrupted = batch.input.cwiseProduct(batch.mask);
  const Mat<S>& input = masked ? t.corrupted : batch.input;
  Forward(params, input, batch.actions, t);
  const Eigen::Index rows = batch.input.rows();
  t.grad_decoder.resize(decoder_.size());
  t.grad_encoder.resize(encoder_.size());
  Mat<S>& error = t.grad_decoder.back();
  error = t.decoder_out.back() - batch.target;
  t.per_sample = error.rowwise().squaredNorm() / S(input_size_);
  const double loss = static_cast<double>(t.per_sample.dot(batch.weights)) / rows;
  if (gradient == nullptr) return loss;

  // d/dy of (1 / rows) sum_i w_i |y_i - t_i|^2 / D, in place of the error.
  error.array().colwise() *= batch.weights.array() * (S(2) / S(rows * input_size_));
  for (size_t j = decoder_.size(); j-- > 0;) {
    ActivationBackward(DecoderActivation(j), t.decoder_pre[j], t.decoder_out[j], t.grad_decoder[j]);
    Mat<S>& grad_in = j > 0       ? t.grad_decoder[j - 1]
                      : dynamics_ ? t.grad_code
                                  : t.grad_encoder.back();
    TiedBackward(decoder_[j], params, DecoderInput(t, j), t.grad_decoder[j], *gradient, &grad_in);
    // Its own bias is final; the shared weights get the encoder's part below.
    BlockReady(sink, decoder_[j].bias_offset, decoder_[j].tied.in);
  }
  if (dynamics_) {
    DenseBackward(*dynamics_, params, t.dynamics_in, t.grad_code, *gradient, &t.grad_dynamics_in);
    BlockReady(sink, *dynamics_);
    t.grad_encoder.back() = t.grad_dynamics_in.leftCols(latent_);
  }
  for (size_t i = encoder_.size(); i-- > 0;) {
    ActivationBackward(hidden_activation_, t.encoder_pre[i], t.encoder_out[i], t.grad_encoder[i]);
    const Mat<S>& in = i == 0 ? input : t.encoder_out[i - 1];
    DenseBackward(encoder_[i], params, in, t.grad_encoder[i], *gradient,
                  i == 0 ? nullptr : &t.grad_encoder[i - 1]);
    BlockReady(sink, encoder_[i]);
  }
  return loss;
}

template <typename S>
Vec<S> DaeNetwork<S>::InitialParameters(Rng& rng) const {
  Vec<S> params = encode::InitialParameters<S>(layout_, rng);
  // Glorot and Bengio (2010) widen the range 4x for sigmoid units (slope 1/4 at 0).
  if (hidden_activation_ == Activation::kSigmoid) {
    for (const DenseBlock& block : encoder_) {
      params.segment(block.weight_offset, static_cast<Eigen::Index>(block.in) * block.out) *= S(4);
    }
  }
  return params;
}

template <typename S>
Mat<S> DaeNetwork<S>::Encode(const Vec<S>& params, const Mat<S>& input) const {
  Mat<S> h = input;
  Mat<S> pre;
  for (const DenseBlock& block : encoder_) {
    DenseForward(block, params, h, pre);
    ApplyActivation(hidden_activation_, pre, h);
  }
  return h;
}

template <typename S>
Mat<S> DaeNetwork<S>::Decode(const Vec<S>& params, const Mat<S>& input,
                             const Mat<S>& actions) const {
  Trace trace;
  Forward(params, input, actions, trace);
  return trace.decoder_out.back();
}

template class DaeNetwork<float>;
template class DaeNetwork<double>;

}  // namespace srl::runtime::encode
