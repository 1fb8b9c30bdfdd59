#include "runtime/report/figures.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "runtime/core/atomic_file.h"
#include "runtime/report/figure_files.h"
#include "runtime/report/line_chart.h"
#include "runtime/report/scatter3d.h"

namespace srl::runtime {
namespace {

// Mean and sample std, over the runs that reached it, of `value` at each iteration index.
template <typename Value>
CurveSeries SeriesOver(const std::string& label,
                       const std::vector<std::vector<IterationRecord>>& runs, Value value) {
  CurveSeries series;
  series.label = label;
  size_t longest = 0;
  for (const auto& run : runs) longest = std::max(longest, run.size());
  for (size_t i = 0; i < longest; ++i) {
    std::vector<double> values;
    double x = 0;
    for (const auto& run : runs) {
      if (i >= run.size()) continue;
      if (values.empty()) x = run[i].rollouts;
      values.push_back(value(run[i]));
    }
    double mean = 0;
    for (double v : values) mean += v;
    mean /= static_cast<double>(values.size());
    double sum_squares = 0;
    for (double v : values) sum_squares += (v - mean) * (v - mean);
    const double std =
        values.size() > 1 ? std::sqrt(sum_squares / static_cast<double>(values.size() - 1)) : 0.0;
    series.x.push_back(x);
    series.mean.push_back(mean);
    series.std.push_back(std);
  }
  return series;
}

unsigned char GreyLevel(double value, const ReconstructionGridOptions& options) {
  const double unit = options.is_signed ? 0.5 + 0.5 * value / options.range : value / options.range;
  if (!(unit > 0.0)) return 0;  // also NaN
  return static_cast<unsigned char>(std::lround(std::min(unit, 1.0) * 255.0));
}

void CheckGrid(const std::vector<Image>& inputs, const std::vector<Image>& reconstructions,
               const ReconstructionGridOptions& options) {
  if (inputs.empty()) throw std::invalid_argument("reconstruction grid: no images");
  if (inputs.size() != reconstructions.size()) {
    throw std::invalid_argument("reconstruction grid: " + std::to_string(inputs.size()) +
                                " inputs but " + std::to_string(reconstructions.size()) +
                                " reconstructions");
  }
  if (options.upscale < 1 || options.upscale > 1000 || !(options.range > 0) ||
      !std::isfinite(options.range)) {
    throw std::invalid_argument("reconstruction grid: upscale must be in [1, 1000], range > 0");
  }
  const int rows = inputs.front().rows(), cols = inputs.front().cols();
  if (rows < 1 || cols < 1) throw std::invalid_argument("reconstruction grid: empty image");
  for (const auto* images : {&inputs, &reconstructions}) {
    for (const Image& image : *images) {
      if (image.rows() != rows || image.cols() != cols) {
        throw std::invalid_argument("reconstruction grid: images of mixed sizes");
      }
    }
  }
}

constexpr double kPanelWidth = 380, kPanelHeight = 320, kRowTitleHeight = 24;
constexpr double kScatterPngScale = 2.0;

// Rows of panels, one row per scatter, one panel per colouring.
void DrawLatentScatters(const std::vector<LatentScatter>& scatters, Canvas& canvas) {
  for (size_t row = 0; row < scatters.size(); ++row) {
    const LatentScatter& scatter = scatters[row];
    const double top = static_cast<double>(row) * (kPanelHeight + kRowTitleHeight);
    const double row_width =
        static_cast<double>(std::max<size_t>(1, scatter.colourings.size())) * kPanelWidth;
    canvas.Text({row_width / 2, top + 18}, scatter.title,
                {13, Rgb{34, 34, 34}, TextAnchor::kMiddle, true});
    if (scatter.colourings.empty()) {
      DrawScatterPanel(scatter.points, Eigen::VectorXd::Zero(scatter.points.rows()), "", "", 0,
                       top + kRowTitleHeight, kPanelWidth, kPanelHeight, canvas);
    }
    for (size_t i = 0; i < scatter.colourings.size(); ++i) {
      const auto& [name, values] = scatter.colourings[i];
      const bool cyclic = i < scatter.cyclic.size() && scatter.cyclic[i];
      DrawScatterPanel(scatter.points, values, name, "", static_cast<double>(i) * kPanelWidth,
                       top + kRowTitleHeight, kPanelWidth, kPanelHeight, canvas, cyclic);
    }
  }
}

}  // namespace

void WriteLatentScatter(const LatentScatter& scatter, const std::string& stem) {
  WriteLatentScatters({scatter}, stem);
}

void WriteLatentScatters(const std::vector<LatentScatter>& scatters, const std::string& stem) {
  if (scatters.empty()) throw std::invalid_argument("latent scatter figure: no scatters");
  size_t columns = 1;
  for (const LatentScatter& scatter : scatters) {
    columns = std::max(columns, scatter.colourings.size());
  }
  const double width = static_cast<double>(columns) * kPanelWidth;
  const double height = static_cast<double>(scatters.size()) * (kPanelHeight + kRowTitleHeight);
  WriteSvgAndPng(
      width, height, kScatterPngScale,
      [&](Canvas& canvas) { DrawLatentScatters(scatters, canvas); }, stem);
}

CurveSeries SeriesFromRuns(const std::string& label,
                           const std::vector<std::vector<IterationRecord>>& runs) {
  return SeriesOver(label, runs, [](const IterationRecord& r) { return r.eval_reward; });
}

CurveSeries MeanPolicySeriesFromRuns(const std::string& label,
                                     const std::vector<std::vector<IterationRecord>>& runs) {
  return SeriesOver(label, runs,
                    [](const IterationRecord& r) { return r.eval_mean_policy_reward; });
}

void WriteLineChart(const LineChart& chart, const std::string& stem) {
  WriteSvgAndPng(
      kLineChartWidth, kLineChartHeight, kChartPngScale,
      [&](Canvas& canvas) { DrawLineChart(chart, kLineChartWidth, kLineChartHeight, canvas); },
      stem);
}

void WriteReconstructionGrid(const std::vector<Image>& inputs,
                             const std::vector<Image>& reconstructions, const std::string& png_path,
                             const ReconstructionGridOptions& options) {
  CheckGrid(inputs, reconstructions, options);
  constexpr int kSeparatorPx = 2;
  constexpr unsigned char kSeparatorGrey = 200;
  const int k = options.upscale;
  const int cell_rows = inputs.front().rows() * k, cell_cols = inputs.front().cols() * k;
  const int count = static_cast<int>(inputs.size());
  cv::Mat grid(2 * cell_rows + 3 * kSeparatorPx, count * cell_cols + (count + 1) * kSeparatorPx,
               CV_8UC1, cv::Scalar(kSeparatorGrey));
  for (int row = 0; row < 2; ++row) {
    const std::vector<Image>& images = row == 0 ? inputs : reconstructions;
    for (int i = 0; i < count; ++i) {
      const int top = kSeparatorPx + row * (cell_rows + kSeparatorPx);
      const int left = kSeparatorPx + i * (cell_cols + kSeparatorPx);
      const Image& image = images[i];
      for (int r = 0; r < cell_rows; ++r) {
        unsigned char* out = grid.ptr<unsigned char>(top + r) + left;
        for (int c = 0; c < cell_cols; ++c) out[c] = GreyLevel(image.pixels(r / k, c / k), options);
      }
    }
  }
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", grid, bytes)) {
    throw std::runtime_error(png_path + ": PNG encoding failed");
  }
  WriteFileAtomically(png_path, std::string(bytes.begin(), bytes.end()));
}

void WriteReconstructionGrid(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& reconstructions,
                             int width, int height, const std::string& png_path,
                             const ReconstructionGridOptions& options) {
  if (width < 1 || height < 1 || inputs.cols() != static_cast<Eigen::Index>(width) * height ||
      reconstructions.cols() != inputs.cols()) {
    throw std::invalid_argument("reconstruction grid: rows of " + std::to_string(inputs.cols()) +
                                " and " + std::to_string(reconstructions.cols()) +
                                " values for images of " + std::to_string(width) + " x " +
                                std::to_string(height));
  }
  auto to_images = [&](const Eigen::MatrixXd& flat) {
    std::vector<Image> images;
    for (Eigen::Index i = 0; i < flat.rows(); ++i) {
      Image image;
      image.pixels.resize(height, width);
      for (int r = 0; r < height; ++r) {
        for (int c = 0; c < width; ++c) image.pixels(r, c) = flat(i, r * width + c);
      }
      images.push_back(std::move(image));
    }
    return images;
  };
  WriteReconstructionGrid(to_images(inputs), to_images(reconstructions), png_path, options);
}

}  // namespace srl::runtime
