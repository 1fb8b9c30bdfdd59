// Dense layers over one flat parameter vector: every layer's weights and biases are blocks of
// a single vector, so the optimiser, cloning and saving see one array. One sample per row.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "runtime/core/random.h"

// Training must be reproducible bit for bit: Eigen's products stay on one thread.
#if defined(_OPENMP) && !defined(EIGEN_DONT_PARALLELIZE)
#error "the networks need EIGEN_DONT_PARALLELIZE (or no OpenMP) for bit-identical training"
#endif

namespace srl::runtime::encode {

/// Activations and their gradients: one sample per row, stored row by row. With this order
/// Eigen's products read every weight matrix as stored, in both directions (docs/encoders.md).
template <typename S>
using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// A weight matrix as it lies in the parameter vector: column-major, in x out.
template <typename S>
using WeightMat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <typename S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <typename S>
using RowVec = Eigen::Matrix<S, 1, Eigen::Dynamic>;

/// `src` in S and row-major; `ToColumns` the way back. Tile by tile: a plain assignment
/// between the two orders strides a whole column apart in one of them for every element.
template <typename S>
Mat<S> ToRows(const Eigen::MatrixXd& src);
template <typename S>
Eigen::MatrixXd ToColumns(const Mat<S>& src);

/// Where a dense layer y = x W + b (x: batch x in, W: in x out) lives in the parameter vector.
struct DenseBlock {
  int in = 0;
  int out = 0;
  Eigen::Index weight_offset = 0;  // W, column-major in x out
  Eigen::Index bias_offset = 0;    // b, out entries, right after W
};

/// A decoder layer y = x W^T + c sharing W with `tied` and owning its bias c.
struct TiedBlock {
  DenseBlock tied;               // the encoder layer whose weights are reused
  Eigen::Index bias_offset = 0;  // c, tied.in entries
};

/// Hands out consecutive blocks of the flat parameter vector.
class ParameterLayout {
 public:
  DenseBlock AddDense(int in, int out);
  TiedBlock AddTied(const DenseBlock& encoder_layer);
  /// A free block of `count` parameters (e.g. a learned scalar); returns its offset.
  Eigen::Index AddBlock(Eigen::Index count);
  Eigen::Index size() const { return size_; }
  /// Ranges [offset, offset + count) that hold weight matrices (initialised randomly).
  const std::vector<DenseBlock>& dense_blocks() const { return dense_; }

 private:
  Eigen::Index size_ = 0;
  std::vector<DenseBlock> dense_;
};

/// y = x W + b. `y` is resized.
template <typename S>
void DenseForward(const DenseBlock& block, const Vec<S>& params, const Mat<S>& x, Mat<S>& y);

/// How a backward pass writes the gradient by the layer's input.
enum class InputGradient { kSet, kAdd };

/// Accumulates dW += x^T dy, db += colsum(dy) into `grad`; if `dx` is given, sets (or, with
/// kAdd, adds to) dx = dy W^T.
template <typename S>
void DenseBackward(const DenseBlock& block, const Vec<S>& params, const Mat<S>& x, const Mat<S>& dy,
                   Vec<S>& grad, Mat<S>* dx, InputGradient mode = InputGradient::kSet);

/// y = x W^T + c for the tied decoder layer.
template <typename S>
void TiedForward(const TiedBlock& block, const Vec<S>& params, const Mat<S>& x, Mat<S>& y);

/// Accumulates dW += dy^T x (the transpose of the tied use), dc += colsum(dy); dx = dy W.
template <typename S>
void TiedBackward(const TiedBlock& block, const Vec<S>& params, const Mat<S>& x, const Mat<S>& dy,
                  Vec<S>& grad, Mat<S>* dx);

/// Glorot-uniform weights (U(-r, r), r = sqrt(6 / (in + out))) for every dense block, drawn
/// block by block in column-major order; every other parameter is zero.
template <typename S>
Vec<S> InitialParameters(const ParameterLayout& layout, Rng& rng);

}  // namespace srl::runtime::encode
