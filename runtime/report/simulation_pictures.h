// The pictures of `srl simulate`: the pendulum camera's frames and contact sheets, and the
// tactile scene and electrode readings. run/ simulates and hands over plain values; the
// pixels and the files are drawn here.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "runtime/core/image.h"

namespace srl::runtime {

/// "frame-NNNN.png" with at least four digits, as many as `steps - 1` needs.
std::string FrameName(long step, long steps);

struct CameraFramesOptions {
  int upscale = 10;        // nearest-neighbour factor of frames/frame-NNNN.png
  int sheet_upscale = 4;   // of the contact sheets
  int sheet_columns = 20;  // frames per row of the contact sheets
};

/// The camera frames of a simulation, `images[k]` at the start of step k and (when not
/// empty) `differences[k]` beside it, written into `folder`: frames/frame-NNNN.png upscaled,
/// frames-native/frame-NNNN.png at sensor resolution, contact_sheet.png and, with
/// differences, difference_sheet.png with the largest |difference| at black/white (returned
/// in *difference_range). Returns the files in the order written.
/// @throws std::invalid_argument for bad options, std::runtime_error when writing fails.
std::vector<std::string> WriteCameraFrames(const std::vector<Image>& images,
                                           const std::vector<Image>& differences,
                                           const std::string& folder,
                                           const CameraFramesOptions& options,
                                           double* difference_range);

/// The tactile platform's parts, in metres.
struct TactileSceneGeometry {
  double pole_height_m = 0.0;
  double pole_radius_m = 0.0;
  double top_plate_radius_m = 0.0;
  double top_plate_thickness_m = 0.0;
  double fingertip_diameter_m = 0.0;
  double fingertip_length_m = 0.0;
};

/// One moment of the tactile scene.
struct TactileSceneMoment {
  double time_s = 0.0;
  double alpha_rad = 0.0;  // roll of the pole, about x
  double beta_rad = 0.0;   // pitch, about y
  Eigen::Vector3d fingertip_m = Eigen::Vector3d::Zero();  // centre of the tip sphere
  /// Mean contact force on the fingertip (N) and mean contact point (m, from the tip-sphere
  /// centre) of the last reading window.
  Eigen::Vector3d contact_force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d contact_point_m = Eigen::Vector3d::Zero();
  double reward = 0.0;
};

/// The scene as a PNG of two views side by side, each frame_height_px high: side view (x-z,
/// the pole's roll seen as its x lean) and front view (y-z), pole, top plate, fingertip
/// capsule and the contact force as an arrow, under two lines of time, reward and angles.
/// @throws std::runtime_error when writing fails.
void WriteTactileFrame(const TactileSceneGeometry& geometry, const TactileSceneMoment& moment,
                       int frame_height_px, const std::string& path);

/// Electrode readings over time as a PNG: one row per electrode, one column per sample,
/// viridis from the lowest to the highest reading, white lines between roll-outs.
/// `readings[r]` holds roll-out r's steps as rows of `samples` readings of `electrodes`
/// values each (sample-major).
/// @throws std::runtime_error when writing fails.
void WriteElectrodeReadings(const std::vector<Eigen::MatrixXd>& readings, int electrodes,
                            int samples, const std::string& path);

}  // namespace srl::runtime
