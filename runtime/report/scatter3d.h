// 3-D scatter panels of latent spaces: points in a data box seen in a fixed oblique
// orthographic view, painted far to near, coloured by a value with a viridis colour bar.
#pragma once

#include <Eigen/Core>
#include <string>

#include "runtime/report/canvas.h"

namespace srl::runtime {

/// The viewing direction: azimuth about the vertical (third) axis from the first axis, and
/// elevation above the plane of the first two.
struct ScatterView {
  double azimuth_deg = -60;
  double elevation_deg = 25;
};

/// Maps a data box [low, high] (per axis) onto the cube [-1, 1]^3, then projects it
/// orthographically along the view, scaled so that the cube's outline just fits in the
/// rectangle of half-extents (half_width, half_height) around `centre`.
class ScatterProjection {
 public:
  ScatterProjection(const Eigen::Vector3d& low, const Eigen::Vector3d& high, Point centre,
                    double half_width, double half_height, ScatterView view = {});
  /// Canvas position of a data point (y down).
  Point Project(const Eigen::Vector3d& data_point) const;
  /// Distance towards the viewer: nearer points have larger depth.
  double Depth(const Eigen::Vector3d& data_point) const;
  /// Canvas units per unit of the normalised cube.
  double scale() const { return scale_; }
  /// The data point at normalised cube coordinates in [-1, 1]^3.
  Eigen::Vector3d FromCube(const Eigen::Vector3d& cube_point) const;

 private:
  Eigen::Vector3d ToCube(const Eigen::Vector3d& data_point) const;
  Eigen::Vector3d low_, high_, right_, up_, towards_viewer_;
  Point centre_;
  double scale_ = 1;
};

/// Per-axis [min, max] of the finite rows of an N x 3 matrix; an axis without spread gets
/// ±0.5 around its value (or [-0.5, 0.5] without finite values).
void DataBox(const Eigen::MatrixXd& points, Eigen::Vector3d& low, Eigen::Vector3d& high);

/// Where DrawScatterPanel puts the data box of `points` in its rectangle (which depends on
/// whether the panel has a title and a colour bar).
ScatterProjection PanelProjection(const Eigen::MatrixXd& points, bool has_title,
                                  bool has_colour_bar, double left, double top, double width,
                                  double height);

/// One panel in the rectangle (left, top, width, height): title, axes box with ticks, the
/// points, and (unless colour_name is empty) a colour bar for `colour`: viridis over the
/// values' finite range, or with `cyclic` CyclicColour over [-pi, pi].
/// @throws std::invalid_argument when points is not N x 3 or colour is not N long.
void DrawScatterPanel(const Eigen::MatrixXd& points, const Eigen::VectorXd& colour,
                      const std::string& colour_name, const std::string& title, double left,
                      double top, double width, double height, Canvas& canvas, bool cyclic = false);

}  // namespace srl::runtime
