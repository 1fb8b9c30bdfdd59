// A grey-scale image as a value: rows x cols doubles, row-major when flattened.
// Keeps OpenCV types out of every header.
#pragma once

#include <Eigen/Core>

namespace srl::runtime {

using ImageArray = Eigen::Array<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Image {
  ImageArray pixels;  // pixels(row, col); row 0 is the top of the picture

  int rows() const { return static_cast<int>(pixels.rows()); }
  int cols() const { return static_cast<int>(pixels.cols()); }
  /// Row-major flattening: the layout of camera observations.
  Eigen::VectorXd Flatten() const {
    return Eigen::Map<const Eigen::VectorXd>(pixels.data(), pixels.size());
  }
};

}  // namespace srl::runtime
