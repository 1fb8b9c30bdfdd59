// Figures of results: learning curves (mean ± std over seeds), 3-D latent-space scatters and
// reconstruction grids, each written as SVG (hand-written text) and PNG (OpenCV) files.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "runtime/core/image.h"
#include "runtime/report/iteration_record.h"

namespace srl::runtime {

/// How a curve is drawn. The defaults give each series its own colour, solid, with error
/// bars; a variant's mean-policy curve reads best in its stochastic curve's colour, dashed.
struct CurveStyle {
  int colour_index = -1;  // into SeriesPalette() (canvas.h), modulo its size; -1: position
  bool dashed = false;
  bool error_bars = true;  // false: the mean line and markers only
};

/// One curve: y mean and sample std over seeds at each x (x = roll-outs so far).
struct CurveSeries {
  std::string label;  // legend text, e.g. "vae5_dyn (5 runs)"
  std::vector<double> x, mean, std;
  CurveStyle style = {};
};

struct LineChart {
  std::string title, x_label = "roll-outs", y_label = "average reward per step";
  std::vector<CurveSeries> series;  // by default with error bars (mean ± std), own colours
};

/// Writes <stem>.svg and <stem>.png (atomically). A chart without points still gets axes.
/// @throws std::invalid_argument when a series' x, mean and std differ in length,
///         std::runtime_error on I/O failure.
void WriteLineChart(const LineChart& chart, const std::string& stem);

/// Mean ± sample std over runs of eval_reward at each iteration (x = rollouts). Runs of
/// different length: each x uses the runs that reached it (std 0 where only one did). Failed
/// runs are excluded by the caller. The x of a point is that of the first run reaching it.
CurveSeries SeriesFromRuns(const std::string& label,
                           const std::vector<std::vector<IterationRecord>>& runs);
/// Same for eval_mean_policy_reward (the mean policy, no exploration).
CurveSeries MeanPolicySeriesFromRuns(const std::string& label,
                                     const std::vector<std::vector<IterationRecord>>& runs);

/// A latent space: one point per sample (first three latent dimensions; fewer dims are padded
/// with zeros) and a colour value per point for each colouring.
struct LatentScatter {
  std::string title;
  Eigen::MatrixXd points;                                           // N x 3
  std::vector<std::pair<std::string, Eigen::VectorXd>> colourings;  // e.g. {"angle", theta}
  /// Per colouring (missing entries: false): the values are angles in radians, coloured on
  /// a cyclic map over (-pi, pi] so that -pi and pi look alike.
  std::vector<bool> cyclic;
};

/// One panel per colouring (3-D scatter, fixed oblique orthographic view, axes box, colour
/// bar with the colouring's name and range); writes <stem>.svg and <stem>.png.
/// @throws std::invalid_argument when points is not N x 3 or a colouring is not N long,
///         std::runtime_error on I/O failure.
void WriteLatentScatter(const LatentScatter& scatter, const std::string& stem);
/// Several scatters side by side, one row of panels per scatter (e.g. VAE 3 with and without
/// dynamics, Fig. 5). @throws std::invalid_argument for no scatters, and as above.
void WriteLatentScatters(const std::vector<LatentScatter>& scatters, const std::string& stem);

/// How reconstruction grids map intensities to grey levels (the semantics of PngOptions in
/// runtime/report/image_io.h).
struct ReconstructionGridOptions {
  int upscale = 4;         // each pixel becomes upscale x upscale pixels (nearest neighbour)
  bool is_signed = false;  // true: [-range, range] -> black..white, 0 at mid-grey
  double range = 1.0;      // false: [0, range] -> black..white; values outside are clamped
};

/// Input images in the top row, their reconstructions in the row below (same order), with
/// light separators between cells; one grey-level PNG at `png_path`.
/// @throws std::invalid_argument for unequal counts, mixed sizes, no images, upscale < 1 or
///         range <= 0; std::runtime_error on I/O failure.
void WriteReconstructionGrid(const std::vector<Image>& inputs,
                             const std::vector<Image>& reconstructions, const std::string& png_path,
                             const ReconstructionGridOptions& options = {});
/// Same from flattened images, one per row (row-major, `height` rows of `width` pixels: the
/// layout of camera observations and of decoder outputs). A camera observation with its
/// difference image appended (2 x 20 x 20 values) reads as one 20-wide, 40-high image: the
/// frame above its difference.
void WriteReconstructionGrid(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& reconstructions,
                             int width, int height, const std::string& png_path,
                             const ReconstructionGridOptions& options = {});

}  // namespace srl::runtime
