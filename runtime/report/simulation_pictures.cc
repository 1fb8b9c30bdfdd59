#include "runtime/report/simulation_pictures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "runtime/core/atomic_file.h"
#include "runtime/report/image_io.h"

namespace srl::runtime {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

// One view: world (mm) to pixels, looking along the axis that is dropped.
struct View {
  int origin_x = 0;   // pixel column of the pivot
  int origin_y = 0;   // pixel row of the pivot
  double scale = 1.0;  // pixels per mm
  int horizontal = 0;  // world axis drawn to the right: 0 = x (side view), 1 = y (front view)

  cv::Point2d At(const Eigen::Vector3d& p_m) const {
    return {origin_x + scale * 1e3 * p_m[horizontal], origin_y - scale * 1e3 * p_m[2]};
  }
};

cv::Point Px(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16))};
}

void Line(cv::Mat& image, const cv::Point2d& a, const cv::Point2d& b, const cv::Scalar& colour,
          int thickness) {
  cv::line(image, Px(a), Px(b), colour, thickness, cv::LINE_AA, 4);
}

void Disc(cv::Mat& image, const cv::Point2d& centre, double radius_px, const cv::Scalar& colour) {
  cv::circle(image, Px(centre), static_cast<int>(std::lround(radius_px * 16)), colour, cv::FILLED,
             cv::LINE_AA, 4);
}

void DrawView(cv::Mat& image, const View& view, const TactileSceneGeometry& c,
              const TactileSceneMoment& moment) {
  const double alpha = moment.alpha_rad, beta = moment.beta_rad;
  // Pole axis R_x(alpha) R_y(beta) e_z.
  const Eigen::Vector3d axis(std::sin(beta), -std::sin(alpha) * std::cos(beta),
                             std::cos(alpha) * std::cos(beta));
  const Eigen::Vector3d top = c.pole_height_m * axis;
  const cv::Scalar ground(150, 150, 150), pole(40, 90, 200), plate(20, 60, 160),
      finger(60, 160, 60), force_colour(30, 30, 220);
  const Eigen::Vector3d left(-0.03, -0.03, 0.0), right(0.03, 0.03, 0.0);
  Line(image, view.At(left), view.At(right), ground, 2);
  Disc(image, view.At(Eigen::Vector3d::Zero()), 4, ground);
  Line(image, view.At(Eigen::Vector3d::Zero()), view.At(top), pole,
       std::max(2, static_cast<int>(view.scale * 2e3 * c.pole_radius_m)));
  // Top plate: across the axis, in the view's plane.
  Eigen::Vector3d across = Eigen::Vector3d::Zero();
  across[view.horizontal] = 1.0;
  across -= across.dot(axis) * axis;
  across.normalize();
  Line(image, view.At(top - c.top_plate_radius_m * across),
       view.At(top + c.top_plate_radius_m * across), plate,
       std::max(2, static_cast<int>(view.scale * 1e3 * c.top_plate_thickness_m)));
  // Fingertip capsule, upright, the tip sphere's centre at the fingertip position.
  const Eigen::Vector3d& tip = moment.fingertip_m;
  const double radius = 0.5 * c.fingertip_diameter_m;
  const Eigen::Vector3d upper = tip + Eigen::Vector3d(0, 0, c.fingertip_length_m - 2 * radius);
  Line(image, view.At(tip), view.At(upper), finger,
       std::max(1, static_cast<int>(view.scale * 2e3 * radius)));
  Disc(image, view.At(tip), view.scale * 1e3 * radius, finger);
  Disc(image, view.At(upper), view.scale * 1e3 * radius, finger);
  // Contact force on the fingertip: 20 mm per N from the contact point.
  const Eigen::Vector3d& force = moment.contact_force_n;
  if (force.norm() > 1e-6) {
    const Eigen::Vector3d from = tip + moment.contact_point_m;
    cv::arrowedLine(image, Px(view.At(from)), Px(view.At(from + 0.02 * force)), force_colour, 2,
                    cv::LINE_AA, 4, 0.2);
  }
}

cv::Mat DrawFrame(const TactileSceneGeometry& c, const TactileSceneMoment& moment,
                  int height_px) {
  // Each view spans 80 mm across and 150 mm up (-15 .. 135 mm).
  const double scale = height_px / 150.0;
  const int width = static_cast<int>(std::lround(80.0 * scale));
  constexpr int kHeader = 52;  // two lines of text
  cv::Mat image(height_px + kHeader, 2 * width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int v = 0; v < 2; ++v) {
    View view;
    view.horizontal = v;
    view.scale = scale;
    view.origin_x = v * width + width / 2;
    view.origin_y = kHeader + static_cast<int>(std::lround(135.0 * scale));
    DrawView(image, view, c, moment);
    cv::putText(image, v == 0 ? "side (x-z)" : "front (y-z)", {v * width + 8, kHeader + 16},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
  }
  cv::line(image, {width, kHeader}, {width, image.rows}, cv::Scalar(210, 210, 210), 1);
  char text[2][96];
  std::snprintf(text[0], sizeof text[0], "t %.3f s   reward %.2f", moment.time_s, moment.reward);
  std::snprintf(text[1], sizeof text[1], "roll %+.2f deg   pitch %+.2f deg",
                moment.alpha_rad * kRadToDeg, moment.beta_rad * kRadToDeg);
  for (int line = 0; line < 2; ++line) {
    cv::putText(image, text[line], {8, 20 + 22 * line}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  return image;
}

void WriteImage(const cv::Mat& image, const std::string& path) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", image, bytes)) throw std::runtime_error("cannot encode " + path);
  WriteFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

// Readings over time: electrode rows, sample columns; roll-out boundaries as white lines.
cv::Mat DrawReadings(const std::vector<Eigen::MatrixXd>& readings, int electrodes, int samples) {
  long columns = 0;
  for (const Eigen::MatrixXd& r : readings) columns += static_cast<long>(r.rows()) * samples;
  cv::Mat grey(electrodes, static_cast<int>(columns), CV_8UC1);
  double low = 1e300, high = -1e300;
  for (const Eigen::MatrixXd& r : readings) {
    low = std::min(low, r.minCoeff());
    high = std::max(high, r.maxCoeff());
  }
  const double span = std::max(high - low, 1e-12);
  std::vector<int> boundaries;
  int column = 0;
  for (const Eigen::MatrixXd& r : readings) {
    for (Eigen::Index t = 0; t < r.rows(); ++t) {
      for (int k = 0; k < samples; ++k, ++column) {
        for (int e = 0; e < electrodes; ++e) {
          const double v = (r(t, k * electrodes + e) - low) / span;
          grey.at<unsigned char>(e, column) = static_cast<unsigned char>(std::lround(255 * v));
        }
      }
    }
    boundaries.push_back(column);
  }
  cv::Mat colour, large;
  cv::applyColorMap(grey, colour, cv::COLORMAP_VIRIDIS);
  const int row_px = 10, column_px = 2;
  cv::resize(colour, large, {}, column_px, row_px, cv::INTER_NEAREST);
  for (size_t b = 0; b + 1 < boundaries.size(); ++b) {
    cv::line(large, {boundaries[b] * column_px, 0}, {boundaries[b] * column_px, large.rows - 1},
             cv::Scalar(255, 255, 255), 1);
  }
  return large;
}

}  // namespace

std::string FrameName(long step, long steps) {
  const size_t digits = std::max<size_t>(4, std::to_string(steps - 1).size());
  std::string number = std::to_string(step);
  number.insert(0, digits - std::min(digits, number.size()), '0');
  return "frame-" + number + ".png";
}

std::vector<std::string> WriteCameraFrames(const std::vector<Image>& images,
                                           const std::vector<Image>& differences,
                                           const std::string& folder_name,
                                           const CameraFramesOptions& options,
                                           double* difference_range) {
  const std::filesystem::path folder(folder_name);
  const long steps = static_cast<long>(images.size());
  std::vector<std::string> files;
  PngOptions frame_options;
  frame_options.upscale = options.upscale;
  for (long step = 0; step < steps; ++step) {
    const std::string name = FrameName(step, steps);
    const std::string path = (folder / "frames" / name).string();
    WritePng(images[step], path, frame_options);
    files.push_back(path);
    // The same frame at the sensor's own resolution: what the encoder is given.
    const std::string native = (folder / "frames-native" / name).string();
    WritePng(images[step], native);
    files.push_back(native);
  }
  ContactSheetOptions sheet;
  sheet.columns = options.sheet_columns;
  sheet.png.upscale = options.sheet_upscale;
  const std::string sheet_path = (folder / "contact_sheet.png").string();
  WriteContactSheet(images, sheet_path, sheet);
  files.push_back(sheet_path);
  if (!differences.empty()) {
    // Differences are small next to the image: map the largest one to black/white.
    double largest = 0.0;
    for (const Image& d : differences) largest = std::max(largest, d.pixels.abs().maxCoeff());
    const double range = std::max(largest, 1e-12);
    if (difference_range) *difference_range = range;
    sheet.png.is_signed = true;
    sheet.png.range = range;
    const std::string difference_path = (folder / "difference_sheet.png").string();
    WriteContactSheet(differences, difference_path, sheet);
    files.push_back(difference_path);
  }
  return files;
}

void WriteTactileFrame(const TactileSceneGeometry& geometry, const TactileSceneMoment& moment,
                       int frame_height_px, const std::string& path) {
  WriteImage(DrawFrame(geometry, moment, frame_height_px), path);
}

void WriteElectrodeReadings(const std::vector<Eigen::MatrixXd>& readings, int electrodes,
                            int samples, const std::string& path) {
  WriteImage(DrawReadings(readings, electrodes, samples), path);
}

}  // namespace srl::runtime
