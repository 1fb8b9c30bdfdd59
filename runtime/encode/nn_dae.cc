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
  const size_t n_dec = decoder_.size();
  trace.decoder_in.resize(n_dec);
  trace.decoder_pre.resize(n_dec);
  trace.decoder_out.resize(n_dec);
  if (dynamics_) {
    if (actions.rows() != input.rows() || actions.cols() != action_size_) {
      throw std::invalid_argument("encode.dae: actions must be rows x " +
                                  std::to_string(action_size_));
    }
    trace.dynamics_in.resize(input.rows(), latent_ + action_size_);
    trace.dynamics_in << trace.encoder_out.back(), actions;
    DenseForward(*dynamics_, params, trace.dynamics_in, trace.decoder_in[0]);
  } else {
    trace.decoder_in[0] = trace.encoder_out.back();
  }
  for (size_t j = 0; j < n_dec; ++j) {
    if (j > 0) trace.decoder_in[j] = trace.decoder_out[j - 1];
    TiedForward(decoder_[j], params, trace.decoder_in[j], trace.decoder_pre[j]);
    ApplyActivation(DecoderActivation(j), trace.decoder_pre[j], trace.decoder_out[j]);
  }
}

template <typename S>
double DaeNetwork<S>::Loss(const Vec<S>& params, const Batch<S>& batch, Vec<S>* gradient) const {
  Trace trace;
  const Mat<S> corrupted =
      batch.mask.size() == 0 ? batch.input : Mat<S>(batch.input.cwiseProduct(batch.mask));
  Forward(params, corrupted, batch.actions, trace);
  const Eigen::Index rows = batch.input.rows();
  const Mat<S> error = trace.decoder_out.back() - batch.target;
  const Vec<S> per_sample = error.rowwise().squaredNorm() / S(input_size_);
  const double loss = static_cast<double>(per_sample.dot(batch.weights)) / rows;
  if (gradient == nullptr) return loss;

  // d/dy of (1 / rows) sum_i w_i |y_i - t_i|^2 / D.
  Mat<S> grad = error;
  grad.array().colwise() *= batch.weights.array() * (S(2) / S(rows * input_size_));
  Mat<S> grad_in;
  for (size_t j = decoder_.size(); j-- > 0;) {
    ActivationBackward(DecoderActivation(j), trace.decoder_pre[j], trace.decoder_out[j], grad);
    TiedBackward(decoder_[j], params, trace.decoder_in[j], grad, *gradient, &grad_in);
    grad.swap(grad_in);
  }
  if (dynamics_) {
    DenseBackward(*dynamics_, params, trace.dynamics_in, grad, *gradient, &grad_in);
    grad = grad_in.leftCols(latent_);
  }
  for (size_t i = encoder_.size(); i-- > 0;) {
    ActivationBackward(hidden_activation_, trace.encoder_pre[i], trace.encoder_out[i], grad);
    const Mat<S>& in = i == 0 ? corrupted : trace.encoder_out[i - 1];
    DenseBackward(encoder_[i], params, in, grad, *gradient, i == 0 ? nullptr : &grad_in);
    if (i > 0) grad.swap(grad_in);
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
