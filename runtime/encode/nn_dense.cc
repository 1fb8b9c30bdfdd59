#include "runtime/encode/nn_dense.h"

#include <algorithm>
#include <cmath>

namespace srl::runtime::encode {

namespace {

// dst = src block by block in kTile x kTile tiles (8 KiB of doubles: both sides stay in L1).
template <typename Dst, typename Src>
void CopyTiled(const Src& src, Dst& dst) {
  constexpr Eigen::Index kTile = 32;
  dst.resize(src.rows(), src.cols());
  for (Eigen::Index j = 0; j < src.cols(); j += kTile) {
    const Eigen::Index width = std::min(kTile, src.cols() - j);
    for (Eigen::Index i = 0; i < src.rows(); i += kTile) {
      const Eigen::Index height = std::min(kTile, src.rows() - i);
      dst.block(i, j, height, width) =
          src.block(i, j, height, width).template cast<typename Dst::Scalar>();
    }
  }
}

}  // namespace

template <typename S>
Mat<S> ToRows(const Eigen::MatrixXd& src) {
  Mat<S> dst;
  CopyTiled(src, dst);
  return dst;
}

template <typename S>
Eigen::MatrixXd ToColumns(const Mat<S>& src) {
  Eigen::MatrixXd dst;
  CopyTiled(src, dst);
  return dst;
}

DenseBlock ParameterLayout::AddDense(int in, int out) {
  DenseBlock block;
  block.in = in;
  block.out = out;
  block.weight_offset = AddBlock(static_cast<Eigen::Index>(in) * out);
  block.bias_offset = AddBlock(out);
  dense_.push_back(block);
  return block;
}

TiedBlock ParameterLayout::AddTied(const DenseBlock& encoder_layer) {
  TiedBlock block;
  block.tied = encoder_layer;
  block.bias_offset = AddBlock(encoder_layer.in);
  return block;
}

Eigen::Index ParameterLayout::AddBlock(Eigen::Index count) {
  const Eigen::Index offset = size_;
  size_ += count;
  return offset;
}

namespace {

template <typename S>
Eigen::Map<const WeightMat<S>> Weights(const DenseBlock& block, const Vec<S>& params) {
  return Eigen::Map<const WeightMat<S>>(params.data() + block.weight_offset, block.in, block.out);
}

template <typename S>
Eigen::Map<WeightMat<S>> Weights(const DenseBlock& block, Vec<S>& params) {
  return Eigen::Map<WeightMat<S>>(params.data() + block.weight_offset, block.in, block.out);
}

template <typename S>
Eigen::Map<const RowVec<S>> Bias(Eigen::Index offset, Eigen::Index n, const Vec<S>& params) {
  return Eigen::Map<const RowVec<S>>(params.data() + offset, n);
}

template <typename S>
Eigen::Map<RowVec<S>> Bias(Eigen::Index offset, Eigen::Index n, Vec<S>& params) {
  return Eigen::Map<RowVec<S>>(params.data() + offset, n);
}

}  // namespace

template <typename S>
void DenseForward(const DenseBlock& block, const Vec<S>& params, const Mat<S>& x, Mat<S>& y) {
  y.resize(x.rows(), block.out);
  y.rowwise() = Bias(block.bias_offset, block.out, params);
  y.noalias() += x * Weights(block, params);
}

template <typename S>
void DenseBackward(const DenseBlock& block, const Vec<S>& params, const Mat<S>& x, const Mat<S>& dy,
                   Vec<S>& grad, Mat<S>* dx, InputGradient mode) {
  Weights(block, grad).noalias() += x.transpose() * dy;
  Bias(block.bias_offset, block.out, grad) += dy.colwise().sum();
  if (dx == nullptr) return;
  if (mode == InputGradient::kAdd) {
    dx->noalias() += dy * Weights(block, params).transpose();
  } else {
    dx->resize(dy.rows(), block.in);
    dx->noalias() = dy * Weights(block, params).transpose();
  }
}

template <typename S>
void TiedForward(const TiedBlock& block, const Vec<S>& params, const Mat<S>& x, Mat<S>& y) {
  y.resize(x.rows(), block.tied.in);
  y.rowwise() = Bias(block.bias_offset, block.tied.in, params);
  y.noalias() += x * Weights(block.tied, params).transpose();
}

template <typename S>
void TiedBackward(const TiedBlock& block, const Vec<S>& params, const Mat<S>& x, const Mat<S>& dy,
                  Vec<S>& grad, Mat<S>* dx) {
  // y = x W^T + c, so dW = dy^T x (in x out, the shape of W).
  Weights(block.tied, grad).noalias() += dy.transpose() * x;
  Bias(block.bias_offset, block.tied.in, grad) += dy.colwise().sum();
  if (dx != nullptr) {
    dx->resize(dy.rows(), block.tied.out);
    dx->noalias() = dy * Weights(block.tied, params);
  }
}

template <typename S>
Vec<S> InitialParameters(const ParameterLayout& layout, Rng& rng) {
  Vec<S> params = Vec<S>::Zero(layout.size());
  for (const DenseBlock& block : layout.dense_blocks()) {
    const double range = std::sqrt(6.0 / (block.in + block.out));
    const Eigen::Index count = static_cast<Eigen::Index>(block.in) * block.out;
    for (Eigen::Index i = 0; i < count; ++i) {
      params[block.weight_offset + i] = static_cast<S>(UniformReal(rng, -range, range));
    }
  }
  return params;
}

#define SRL_INSTANTIATE_DENSE(S)                                                                 \
  template Mat<S> ToRows<S>(const Eigen::MatrixXd&);                                             \
  template Eigen::MatrixXd ToColumns<S>(const Mat<S>&);                                          \
  template void DenseForward<S>(const DenseBlock&, const Vec<S>&, const Mat<S>&, Mat<S>&);       \
  template void DenseBackward<S>(const DenseBlock&, const Vec<S>&, const Mat<S>&, const Mat<S>&, \
                                 Vec<S>&, Mat<S>*, InputGradient);                               \
  template void TiedForward<S>(const TiedBlock&, const Vec<S>&, const Mat<S>&, Mat<S>&);         \
  template void TiedBackward<S>(const TiedBlock&, const Vec<S>&, const Mat<S>&, const Mat<S>&,   \
                                Vec<S>&, Mat<S>*);                                               \
  template Vec<S> InitialParameters<S>(const ParameterLayout&, Rng&);

SRL_INSTANTIATE_DENSE(float)
SRL_INSTANTIATE_DENSE(double)
#undef SRL_INSTANTIATE_DENSE

}  // namespace srl::runtime::encode
