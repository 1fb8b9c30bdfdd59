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
  trace.z = noise.size() == 0 ? trace.mu : Mat<S>(trace.mu + trace.sigma.cwiseProduct(noise));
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
Vec<S> VaeNetwork<S>::NegativeLogLikelihood(const Trace& trace, const Mat<S>& target) const {
  // -log N(t; m, sigma^2) = 0.5 (log 2 pi + log sigma^2 + (t - m)^2 / sigma^2), summed over D.
  const S log_two_pi = static_cast<S>(std::log(2.0 * std::numbers::pi));
  const auto squared = (target - trace.mean).array().square();
  if (log_variance_head_) {
    const auto& lv = trace.log_variance.array();
    return (S(0.5) * (log_two_pi + lv + squared * (-lv).exp())).matrix().rowwise().sum();
  }
  const S lv = trace.log_variance(0, 0);
  const Vec<S> sum_squared = squared.matrix().rowwise().sum();
  return (S(0.5) * (S(input_size_) * (log_two_pi + lv) + sum_squared.array() * std::exp(-lv)))
      .matrix();
}

template <typename S>
double VaeNetwork<S>::Loss(const Vec<S>& params, const Batch<S>& batch, Vec<S>* gradient) const {
  Trace trace;
  Forward(params, batch.input, batch.actions, batch.noise, trace);
  const Eigen::Index rows = batch.input.rows();
  const Vec<S> per_sample =
      NegativeLogLikelihood(trace, batch.target) + KlToStandardNormal<S>(trace.mu, trace.sigma);
  const double loss = static_cast<double>(per_sample.dot(batch.weights)) / rows;
  if (gradient == nullptr) return loss;

  const Vec<S> scale = batch.weights / S(rows);
  const Mat<S> residual = trace.mean - batch.target;
  Mat<S> grad_mean, grad_log_variance;
  if (log_variance_head_) {
    const Mat<S> precision = (-trace.log_variance.array()).exp().matrix();
    grad_mean = residual.cwiseProduct(precision);
    grad_log_variance = (S(0.5) * (S(1) - residual.array().square() * precision.array())).matrix();
    grad_log_variance.array().colwise() *= scale.array();
    // Clamped entries (exactly at the floor) pass no gradient to the head.
    grad_log_variance =
        (trace.log_variance.array() > MinLogVariance<S>()).select(grad_log_variance, S(0));
  } else {
    const S precision = std::exp(-trace.log_variance(0, 0));
    grad_mean = residual * precision;
    // d/d lv of 0.5 sum_i w_i / rows (D lv + |r_i|^2 e^-lv).
    const Vec<S> sum_squared = residual.rowwise().squaredNorm();
    grad_log_variance.resize(1, 1);
    grad_log_variance(0, 0) =
        S(0.5) * (S(input_size_) * scale.sum() - precision * scale.dot(sum_squared));
  }
  grad_mean.array().colwise() *= scale.array();

  Mat<S> grad_code;
  DecoderBackward(params, trace, grad_mean, grad_log_variance, *gradient, grad_code);
  Mat<S> grad_z;
  if (dynamics_) {
    Mat<S> grad_in;
    DenseBackward(*dynamics_, params, trace.dynamics_in, grad_code, *gradient, &grad_in);
    grad_z = grad_in.leftCols(latent_);
  } else {
    grad_z = grad_code;
  }
  // z = mu + sigma eps, plus the KL: d/dmu = mu, d/dsigma = sigma - 1 / sigma.
  Mat<S> grad_mu = grad_z;
  Mat<S> grad_sigma = batch.noise.size() == 0 ? Mat<S>(Mat<S>::Zero(rows, latent_))
                                              : Mat<S>(grad_z.cwiseProduct(batch.noise));
  Mat<S> kl_mu = trace.mu;
  Mat<S> kl_sigma = (trace.sigma.array() - trace.sigma.array().inverse()).matrix();
  kl_mu.array().colwise() *= scale.array();
  kl_sigma.array().colwise() *= scale.array();
  grad_mu += kl_mu;
  grad_sigma += kl_sigma;
  EncoderBackward(params, batch.input, trace, grad_mu, grad_sigma, *gradient);
  return loss;
}

template <typename S>
void VaeNetwork<S>::DecoderBackward(const Vec<S>& params, const Trace& trace,
                                    const Mat<S>& grad_mean, const Mat<S>& grad_log_variance,
                                    Vec<S>& gradient, Mat<S>& grad_code) const {
  const Mat<S>& last = decoder_.empty() ? trace.code : trace.decoder_out.back();
  Mat<S> grad_h, grad_extra;
  DenseBackward(mean_head_, params, last, grad_mean, gradient, &grad_h);
  if (log_variance_head_) {
    DenseBackward(*log_variance_head_, params, last, grad_log_variance, gradient, &grad_extra);
    grad_h += grad_extra;
  } else if (variance_ == DecoderVariance::kConstant) {
    gradient[log_variance_offset_] += grad_log_variance(0, 0);
  }
  for (size_t j = decoder_.size(); j-- > 0;) {
    ActivationBackward(Activation::kRelu, trace.decoder_pre[j], trace.decoder_out[j], grad_h);
    DenseBackward(decoder_[j], params, j == 0 ? trace.code : trace.decoder_out[j - 1], grad_h,
                  gradient, &grad_extra);
    grad_h.swap(grad_extra);
  }
  grad_code.swap(grad_h);
}

template <typename S>
void VaeNetwork<S>::EncoderBackward(const Vec<S>& params, const Mat<S>& input, const Trace& trace,
                                    const Mat<S>& grad_mu, const Mat<S>& grad_sigma,
                                    Vec<S>& gradient) const {
  const Mat<S>& features = encoder_.empty() ? input : trace.encoder_out.back();
  Mat<S> grad_pre =
      (trace.sigma.array() > static_cast<S>(kMinEncoderSigma)).select(grad_sigma, S(0));
  ActivationBackward(Activation::kSquare, trace.sigma_pre, trace.sigma, grad_pre);
  const bool need_input_grad = !encoder_.empty();
  Mat<S> grad_h, grad_extra;
  DenseBackward(mu_head_, params, features, grad_mu, gradient, need_input_grad ? &grad_h : nullptr);
  DenseBackward(sigma_head_, params, features, grad_pre, gradient,
                need_input_grad ? &grad_extra : nullptr);
  if (!need_input_grad) return;
  grad_h += grad_extra;
  for (size_t i = encoder_.size(); i-- > 0;) {
    ActivationBackward(Activation::kRelu, trace.encoder_pre[i], trace.encoder_out[i], grad_h);
    DenseBackward(encoder_[i], params, i == 0 ? input : trace.encoder_out[i - 1], grad_h, gradient,
                  i == 0 ? nullptr : &grad_extra);
    if (i > 0) grad_h.swap(grad_extra);
  }
}

template <typename S>
typename VaeNetwork<S>::ElboTerms VaeNetwork<S>::Elbo(const Vec<S>& params,
                                                      const Batch<S>& batch) const {
  Trace trace;
  Forward(params, batch.input, batch.actions, batch.noise, trace);
  const double rows = static_cast<double>(batch.input.rows());
  ElboTerms terms;
  terms.log_likelihood =
      -static_cast<double>(NegativeLogLikelihood(trace, batch.target).dot(batch.weights)) / rows;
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
