#include "runtime/encode/nn_vae.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace srl::runtime::encode {

template <typename S>
S MinLogVariance() {
  return static_cast<S>(2.0 * std::log(kMinDecoderSigma));
}

template <typename S>
Vec<S> KlToStandardNormal(const Mat<S>& mu, const Mat<S>& sigma) {
  const auto variance = sigma.array().square();
  return (S(0.5) * (mu.array().square() + variance - variance.log() - S(1)))
      .matrix()
      .rowwise()
      .sum();
}

template <typename S>
VaeNetwork<S>::VaeNetwork(int input_size, const std::vector<int>& hidden, int latent,
                          int action_size, DecoderVariance variance, double fixed_sigma)
    : input_size_(input_size),
      latent_(latent),
      action_size_(action_size),
      variance_(variance),
      fixed_log_variance_(2.0 * std::log(fixed_sigma)) {
  if (input_size <= 0 || latent <= 0 || action_size < 0 || !(fixed_sigma > 0.0)) {
    throw std::invalid_argument("encode.vae: sizes and the fixed sigma must be positive");
  }
  int width = input_size;
  for (int size : hidden) {
    if (size <= 0) throw std::invalid_argument("encode.vae: layer sizes must be positive");
    encoder_.push_back(layout_.AddDense(width, size));
    width = size;
  }
  mu_head_ = layout_.AddDense(width, latent);
  sigma_head_ = layout_.AddDense(width, latent);
  if (action_size > 0) dynamics_ = layout_.AddDense(latent + action_size, latent);
  width = latent;
  for (auto it = hidden.rbegin(); it != hidden.rend(); ++it) {
    decoder_.push_back(layout_.AddDense(width, *it));
    width = *it;
  }
  mean_head_ = layout_.AddDense(width, input_size);
  if (variance == DecoderVariance::kHead) log_variance_head_ = layout_.AddDense(width, input_size);
  if (variance == DecoderVariance::kConstant) log_variance_offset_ = layout_.AddBlock(1);
}

template <typename S>
Vec<S> VaeNetwork<S>::InitialParameters(Rng& rng) const {
  Vec<S> params = encode::InitialParameters<S>(layout_, rng);
  // sigma_enc = a^2 starts near 1, the prior's width: log sigma stays finite and the KL small.
  params.segment(sigma_head_.bias_offset, latent_).setOnes();
  return params;
}

template <typename S>
std::unique_ptr<NetworkWorkspace> VaeNetwork<S>::MakeWorkspace() const {
  return std::make_unique<Trace>();
}

template <typename S>
typename VaeNetwork<S>::Trace& VaeNetwork<S>::TraceOf(NetworkWorkspace& workspace) {
  Trace* trace = dynamic_cast<Trace*>(&workspace);
  if (trace == nullptr) throw std::invalid_argument("encode.vae: workspace of another network");
  return *trace;
}

template <typename S>
void VaeNetwork<S>::Forward(const Vec<S>& params, const Mat<S>& input, const Mat<S>& actions,
                            const Mat<S>& noise, Trace& trace) const {
  trace.encoder_pre.resize(encoder_.size());
  trace.encoder_out.resize(encoder_.size());
  for (size_t i = 0; i < encoder_.size(); ++i) {
    DenseForward(encoder_[i], params, i == 0 ? input : trace.encoder_out[i - 1],
                 trace.encoder_pre[i]);
    ApplyActivation(Activation::kRelu, trace.encoder_pre[i], trace.encoder_out[i]);
  }
  const Mat<S>& features = encoder_.empty() ? input : trace.encoder_out.back();
  DenseForward(mu_head_, params, features, trace.mu);
  DenseForward(sigma_head_, params, features, trace.sigma_pre);
  ApplyActivation(Activation::kSquare, trace.sigma_pre, trace.sigma);
  trace.sigma = trace.sigma.cwiseMax(static_cast<S>(kMinEncoderSigma));
  // Reparameterisation: z = mu + sigma * eps.
  if (noise.size() == 0) {
    trace.z = trace.mu;
  } else {
    trace.z = trace.mu + trace.sigma.cwiseProduct(noise);
  }
  if (dynamics_) {
    if (actions.rows() != input.rows() || actions.cols() != action_size_) {
      throw std::invalid_argument("encode.vae: actions must be rows x " +
                                  std::to_string(action_size_));
    }
    trace.dynamics_in.resize(input.rows(), latent_ + action_size_);
    trace.dynamics_in << trace.z, actions;
    DenseForward(*dynamics_, params, trace.dynamics_in, trace.code);
  } else {
    trace.code = trace.z;
  }
  trace.decoder_pre.resize(decoder_.size());
  trace.decoder_out.resize(decoder_.size());
  for (size_t j = 0; j < decoder_.size(); ++j) {
    DenseForward(decoder_[j], params, j == 0 ? trace.code : trace.decoder_out[j - 1],
                 trace.decoder_pre[j]);
    ApplyActivation(Activation::kRelu, trace.decoder_pre[j], trace.decoder_out[j]);
  }
  const Mat<S>& last = decoder_.empty() ? trace.code : trace.decoder_out.back();
  DenseForward(mean_head_, params, last, trace.mean);
  if (log_variance_head_) {
    DenseForward(*log_variance_head_, params, last, trace.log_variance);
    trace.log_variance = trace.log_variance.cwiseMax(MinLogVariance<S>());
  } else {
    trace.log_variance.resize(1, 1);
    trace.log_variance(0, 0) = variance_ == DecoderVariance::kConstant
                                   ? params[log_variance_offset_]
                                   : static_cast<S>(fixed_log_variance_);
  }
}

template <typename S>
void VaeNetwork<S>::OutputLayer(const Mat<S>& target, bool with_gradient, Trace& t) const {
  // -log N(t; m, sigma^2) = 0.5 (log 2 pi + lv + r^2 e^-lv) summed over D, r = m - t;
  // d/dm = r e^-lv, d/dlv = 0.5 (1 - r^2 e^-lv), each times the sample's scale w_i / rows.
  // Row by row, so that the row's residual and precision stay in L1 between the terms.
  const S log_two_pi = static_cast<S>(std::log(2.0 * std::numbers::pi));
  const Eigen::Index rows = target.rows();
  t.nll.resize(rows);
  if (with_gradient) {
    t.grad_mean.resize(rows, input_size_);
    if (log_variance_head_) t.grad_log_variance.resize(rows, input_size_);
  }
  if (log_variance_head_) {
    const S floor = MinLogVariance<S>();
    for (Eigen::Index i = 0; i < rows; ++i) {
      const auto lv = t.log_variance.row(i).array();
      t.residual = t.mean.row(i) - target.row(i);
      t.precision = (-lv).exp().matrix();
      const auto r = t.residual.array();
      const auto p = t.precision.array();
      t.nll[i] = S(0.5) * (log_two_pi + lv + r.square() * p).sum();
      if (!with_gradient) continue;
      const S scale = t.scale[i];
      t.grad_mean.row(i).array() = r * p * scale;
      // Clamped entries (exactly at the floor) pass no gradient to the head.
      t.grad_log_variance.row(i).array() =
          (lv > floor).select(S(0.5) * (S(1) - r.square() * p) * scale, S(0));
    }
    return;
  }
  const S lv = t.log_variance(0, 0);
  const S precision = std::exp(-lv);
  S weighted_squares = 0;  // sum_i scale_i |r_i|^2
  for (Eigen::Index i = 0; i < rows; ++i) {
    t.residual = t.mean.row(i) - target.row(i);
    const S squares = t.residual.squaredNorm();
    t.nll[i] = S(0.5) * (S(input_size_) * (log_two_pi + lv) + squares * precision);
    if (!with_gradient) continue;
    t.grad_mean.row(i) = t.residual * (precision * t.scale[i]);
    weighted_squares += t.scale[i] * squares;
  }
  if (with_gradient) {
    // d/d lv of 0.5 sum_i scale_i (D lv + |r_i|^2 e^-lv).
    t.grad_log_variance.resize(1, 1);
    t.grad_log_variance(0, 0) =
        S(0.5) * (S(input_size_) * t.scale.sum() - precision * weighted_squares);
  }
}

template <typename S>
double VaeNetwork<S>::Loss(const Vec<S>& params, const Batch<S>& batch, Vec<S>* gradient,
                           NetworkWorkspace& workspace, GradientSink* sink) const {
  Trace& t = TraceOf(workspace);
  Forward(params, batch.input, batch.actions, batch.noise, t);
  const Eigen::Index rows = batch.input.rows();
  t.scale = batch.weights / S(rows);
  OutputLayer(batch.target, gradient != nullptr, t);
  const double loss =
      static_cast<double>((t.nll + KlToStandardNormal<S>(t.mu, t.sigma)).dot(batch.weights)) / rows;
  if (gradient == nullptr) return loss;

  DecoderBackward(params, t, *gradient, sink);
  if (dynamics_) {
    DenseBackward(*dynamics_, params, t.dynamics_in, t.grad_code, *gradient, &t.grad_dynamics_in);
    BlockReady(sink, *dynamics_);
    t.grad_z = t.grad_dynamics_in.leftCols(latent_);
  } else {
    t.grad_z = t.grad_code;
  }
  // z = mu + sigma eps, plus the KL: d/dmu = mu, d/dsigma = sigma - 1 / sigma.
  t.grad_mu = t.grad_z + (t.mu.array().colwise() * t.scale.array()).matrix();
  t.grad_sigma =
      ((t.sigma.array() - t.sigma.array().inverse()).colwise() * t.scale.array()).matrix();
  if (batch.noise.size() != 0) t.grad_sigma += t.grad_z.cwiseProduct(batch.noise);
  EncoderBackward(params, batch.input, t, *gradient, sink);
  return loss;
}

template <typename S>
void VaeNetwork<S>::DecoderBackward(const Vec<S>& params, Trace& t, Vec<S>& gradient,
                                    GradientSink* sink) const {
  t.grad_decoder_out.resize(decoder_.size());
  const Mat<S>& last = decoder_.empty() ? t.code : t.decoder_out.back();
  Mat<S>& grad_last = decoder_.empty() ? t.grad_code : t.grad_decoder_out.back();
  DenseBackward(mean_head_, params, last, t.grad_mean, gradient, &grad_last);
  BlockReady(sink, mean_head_);
  if (log_variance_head_) {
    DenseBackward(*log_variance_head_, params, last, t.grad_log_variance, gradient, &grad_last,
                  InputGradient::kAdd);
    BlockReady(sink, *log_variance_head_);
  } else if (variance_ == DecoderVariance::kConstant) {
    gradient[log_variance_offset_] += t.grad_log_variance(0, 0);
    BlockReady(sink, log_variance_offset_, 1);
  }
  for (size_t j = decoder_.size(); j-- > 0;) {
    ActivationBackward(Activation::kRelu, t.decoder_pre[j], t.decoder_out[j],
                       t.grad_decoder_out[j]);
    DenseBackward(decoder_[j], params, j == 0 ? t.code : t.decoder_out[j - 1],
                  t.grad_decoder_out[j], gradient,
                  j == 0 ? &t.grad_code : &t.grad_decoder_out[j - 1]);
    BlockReady(sink, decoder_[j]);
  }
}

template <typename S>
void VaeNetwork<S>::EncoderBackward(const Vec<S>& params, const Mat<S>& input, Trace& t,
                                    Vec<S>& gradient, GradientSink* sink) const {
  t.grad_encoder_out.resize(encoder_.size());
  const Mat<S>& features = encoder_.empty() ? input : t.encoder_out.back();
  t.grad_sigma_pre =
      (t.sigma.array() > static_cast<S>(kMinEncoderSigma)).select(t.grad_sigma, S(0));
  ActivationBackward(Activation::kSquare, t.sigma_pre, t.sigma, t.grad_sigma_pre);
  Mat<S>* grad_features = encoder_.empty() ? nullptr : &t.grad_encoder_out.back();
  DenseBackward(mu_head_, params, features, t.grad_mu, gradient, grad_features);
  BlockReady(sink, mu_head_);
  DenseBackward(sigma_head_, params, features, t.grad_sigma_pre, gradient, grad_features,
                InputGradient::kAdd);
  BlockReady(sink, sigma_head_);
  for (size_t i = encoder_.size(); i-- > 0;) {
    ActivationBackward(Activation::kRelu, t.encoder_pre[i], t.encoder_out[i],
                       t.grad_encoder_out[i]);
    DenseBackward(encoder_[i], params, i == 0 ? input : t.encoder_out[i - 1], t.grad_encoder_out[i],
                  gradient, i == 0 ? nullptr : &t.grad_encoder_out[i - 1]);
    BlockReady(sink, encoder_[i]);
  }
}

template <typename S>
typename VaeNetwork<S>::ElboTerms VaeNetwork<S>::Elbo(const Vec<S>& params,
                                                      const Batch<S>& batch) const {
  Trace trace;
  Forward(params, batch.input, batch.actions, batch.noise, trace);
  OutputLayer(batch.target, false, trace);
  const double rows = static_cast<double>(batch.input.rows());
  ElboTerms terms;
  terms.log_likelihood = -static_cast<double>(trace.nll.dot(batch.weights)) / rows;
  terms.kl =
      static_cast<double>(KlToStandardNormal<S>(trace.mu, trace.sigma).dot(batch.weights)) / rows;
  return terms;
}

template <typename S>
Mat<S> VaeNetwork<S>::Encode(const Vec<S>& params, const Mat<S>& input) const {
  Mat<S> h = input;
  Mat<S> pre;
  for (const DenseBlock& block : encoder_) {
    DenseForward(block, params, h, pre);
    ApplyActivation(Activation::kRelu, pre, h);
  }
  Mat<S> mu;
  DenseForward(mu_head_, params, h, mu);
  return mu;
}

template <typename S>
Mat<S> VaeNetwork<S>::EncodeSigma(const Vec<S>& params, const Mat<S>& input) const {
  Trace trace;
  Forward(params, input, Mat<S>::Zero(input.rows(), action_size_), Mat<S>(), trace);
  return trace.sigma;
}

template <typename S>
Mat<S> VaeNetwork<S>::Decode(const Vec<S>& params, const Mat<S>& input,
                             const Mat<S>& actions) const {
  Trace trace;
  Forward(params, input, actions, Mat<S>(), trace);
  return trace.mean;
}

template Vec<float> KlToStandardNormal<float>(const Mat<float>&, const Mat<float>&);
template Vec<double> KlToStandardNormal<double>(const Mat<double>&, const Mat<double>&);
template class VaeNetwork<float>;
template class VaeNetwork<double>;

}  // namespace srl::runtime::encode
