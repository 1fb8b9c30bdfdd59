#include "runtime/report/simulation_pictures.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

namespace srl::runtime {
namespace {

namespace fs = std::filesystem;

class SimulationPicturesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("srl-simulation-pictures-" + std::to_string(getpid()));
    fs::remove_all(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  fs::path folder_;
};

Image Ramp(int rows, int cols, double scale) {
  Image image;
  image.pixels.resize(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) image.pixels(r, c) = scale * (r * cols + c) / (rows * cols);
  return image;
}

TEST(FrameNameTest, HasAtLeastFourDigitsAndAsManyAsTheLastStepNeeds) {
  EXPECT_EQ(FrameName(7, 200), "frame-0007.png");
  EXPECT_EQ(FrameName(9999, 10000), "frame-9999.png");
  EXPECT_EQ(FrameName(42, 10001), "frame-00042.png");
}

TEST_F(SimulationPicturesTest, CameraFramesAreWrittenUpscaledNativeAndAsSheets) {
  const std::vector<Image> images = {Ramp(4, 5, 1.0), Ramp(4, 5, 0.5), Ramp(4, 5, 0.2)};
  const std::vector<Image> differences = {Ramp(4, 5, 0.0), Ramp(4, 5, -0.25), Ramp(4, 5, 0.1)};
  CameraFramesOptions options;
  options.upscale = 3;
  options.sheet_upscale = 2;
  options.sheet_columns = 2;
  double range = 0.0;
  const std::vector<std::string> files =
      WriteCameraFrames(images, differences, folder_.string(), options, &range);
  const std::string f = folder_.string();
  EXPECT_EQ(files, (std::vector<std::string>{
                       f + "/frames/frame-0000.png", f + "/frames-native/frame-0000.png",
                       f + "/frames/frame-0001.png", f + "/frames-native/frame-0001.png",
                       f + "/frames/frame-0002.png", f + "/frames-native/frame-0002.png",
                       f + "/contact_sheet.png", f + "/difference_sheet.png"}));
  EXPECT_DOUBLE_EQ(range, 0.25 * 19.0 / 20.0);
  const cv::Mat upscaled = cv::imread(files[0], cv::IMREAD_UNCHANGED);
  EXPECT_EQ(upscaled.rows, 12);
  EXPECT_EQ(upscaled.cols, 15);
  const cv::Mat native = cv::imread(files[1], cv::IMREAD_UNCHANGED);
  EXPECT_EQ(native.rows, 4);
  EXPECT_EQ(native.cols, 5);
  EXPECT_FALSE(cv::imread(files[7], cv::IMREAD_UNCHANGED).empty());
  // Without differences there is no difference sheet and the range is left alone.
  range = -1.0;
  EXPECT_EQ(WriteCameraFrames(images, {}, (folder_ / "plain").string(), options, &range).size(),
            7u);
  EXPECT_EQ(range, -1.0);
}

TEST_F(SimulationPicturesTest, ElectrodeReadingsHaveARowPerElectrodeAndAColumnPerSample) {
  // Two roll-outs of 3 and 2 steps, 2 samples of 4 electrodes per step.
  std::vector<Eigen::MatrixXd> readings = {Eigen::MatrixXd::Random(3, 8),
                                           Eigen::MatrixXd::Random(2, 8)};
  const std::string path = (folder_ / "electrodes.png").string();
  fs::create_directories(folder_);
  WriteElectrodeReadings(readings, 4, 2, path);
  const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  EXPECT_EQ(image.rows, 4 * 10);
  EXPECT_EQ(image.cols, (3 + 2) * 2 * 2);
}

TEST_F(SimulationPicturesTest, TactileFrameHasTwoViewsUnderItsHeader) {
  TactileSceneGeometry geometry;
  geometry.pole_height_m = 0.1;
  geometry.pole_radius_m = 0.004;
  geometry.top_plate_radius_m = 0.02;
  geometry.top_plate_thickness_m = 0.003;
  geometry.fingertip_diameter_m = 0.015;
  geometry.fingertip_length_m = 0.04;
  TactileSceneMoment moment;
  moment.alpha_rad = 0.1;
  moment.fingertip_m = Eigen::Vector3d(0.0, 0.0, 0.12);
  moment.contact_force_n = Eigen::Vector3d(0.0, 0.0, -1.0);
  fs::create_directories(folder_);
  const std::string path = (folder_ / "frame.png").string();
  WriteTactileFrame(geometry, moment, 300, path);
  const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  EXPECT_EQ(image.rows, 300 + 52);
  EXPECT_EQ(image.cols, 2 * 160);  // 80 mm across at 2 px per mm, twice
}

}  // namespace
}  // namespace srl::runtime
