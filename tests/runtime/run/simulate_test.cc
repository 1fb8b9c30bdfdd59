#include "runtime/run/simulate.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "runtime/core/atomic_file.h"

namespace srl::runtime {
namespace {

namespace fs = std::filesystem;

class SimulateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() /
              ("srl-simulate-" +
               std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  SimulateOptions Options(const std::string& name) const {
    SimulateOptions options;
    options.steps = 30;
    options.seed = 9;
    options.upscale = 2;
    options.sheet_columns = 10;
    options.output_dir = (folder_ / name).string();
    return options;
  }

  fs::path folder_;
};

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST_F(SimulateTest, WritesTrajectoryFramesAndSheets) {
  PendulumConfig world;
  world.reset_probability = 0.1;  // a few resets within 30 steps
  const SimulateOptions options = Options("run");
  const SimulateSummary summary = Simulate(world, CameraConfig{}, options);
  EXPECT_EQ(summary.steps, 30);
  EXPECT_EQ(summary.files.size(), 1u + 2 * 30u + 2u);  // csv, frames twice, two sheets
  EXPECT_GT(summary.rollouts, 1);
  EXPECT_GE(summary.resets, summary.rollouts - 1);

  const std::vector<std::string> csv =
      Lines(ReadFile((fs::path(options.output_dir) / "trajectory.csv").string()));
  ASSERT_EQ(csv.size(), 31u);
  EXPECT_EQ(csv[0], "step,time_s,rollout,theta,thetadot,action,reward,end_reason");
  EXPECT_EQ(csv[1].substr(0, 13), "0,0.000000,0,");
  EXPECT_EQ(csv[30].rfind("29,1.450000," + std::to_string(summary.rollouts - 1) + ",", 0), 0u)
      << csv[30];
  int ends = 0;
  for (size_t i = 1; i < csv.size(); ++i) ends += csv[i].find(",none") == std::string::npos;
  EXPECT_EQ(ends, summary.rollouts);

  const cv::Mat frame = cv::imread(
      (fs::path(options.output_dir) / "frames" / "frame-0029.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(frame.rows, 40);
  EXPECT_EQ(frame.cols, 40);
  const cv::Mat native =
      cv::imread((fs::path(options.output_dir) / "frames-native" / "frame-0029.png").string(),
                 cv::IMREAD_UNCHANGED);
  EXPECT_EQ(native.rows, 20);  // the sensor's own resolution
  EXPECT_EQ(native.cols, 20);
  const cv::Mat sheet = cv::imread((fs::path(options.output_dir) / "contact_sheet.png").string(),
                                   cv::IMREAD_UNCHANGED);
  EXPECT_EQ(sheet.cols, 10 * 80 + 9);  // 10 columns of 20 px x 4, 9 separators
  EXPECT_EQ(sheet.rows, 3 * 80 + 2);
  EXPECT_TRUE(fs::exists(fs::path(options.output_dir) / "difference_sheet.png"));
  EXPECT_GT(summary.difference_range, 0.0);
}

TEST_F(SimulateTest, SameSeedWritesIdenticalFiles) {
  CameraConfig camera;
  camera.pixel_noise_fraction = 0.01;
  const SimulateSummary a = Simulate(PendulumConfig{}, camera, Options("a"));
  const SimulateSummary b = Simulate(PendulumConfig{}, camera, Options("b"));
  ASSERT_EQ(a.files.size(), b.files.size());
  for (size_t i = 0; i < a.files.size(); ++i) {
    EXPECT_EQ(ReadFile(a.files[i]), ReadFile(b.files[i])) << a.files[i];
  }
  SimulateOptions other = Options("c");
  other.seed = 10;
  const SimulateSummary c = Simulate(PendulumConfig{}, camera, other);
  EXPECT_NE(ReadFile(a.files[0]), ReadFile(c.files[0]));
}

TEST_F(SimulateTest, PoliciesParseAndBadOptionsAreRejected) {
  EXPECT_EQ(ParseSimulatePolicy("sine"), SimulatePolicy::kSine);
  EXPECT_EQ(ParseSimulatePolicy("random"), SimulatePolicy::kRandom);
  EXPECT_FALSE(ParseSimulatePolicy("randm").has_value());
  SimulateOptions options = Options("bad");
  options.steps = 0;
  EXPECT_THROW(Simulate(PendulumConfig{}, CameraConfig{}, options), std::invalid_argument);
  PendulumConfig world;
  world.dt_s = -1.0;
  EXPECT_THROW(Simulate(world, CameraConfig{}, Options("bad")), std::invalid_argument);
  EXPECT_FALSE(fs::exists(folder_ / "bad"));
}

TEST_F(SimulateTest, ConstantTorqueHoldsTheCommandedAction) {
  SimulateOptions options = Options("constant");
  options.policy = SimulatePolicy::kConstant;
  options.amplitude_nm = 50.0;  // clipped to 30
  Simulate(PendulumConfig{}, CameraConfig{}, options);
  const std::vector<std::string> csv =
      Lines(ReadFile((fs::path(options.output_dir) / "trajectory.csv").string()));
  for (size_t i = 1; i < csv.size(); ++i) EXPECT_NE(csv[i].find(",30,"), std::string::npos);
}

}  // namespace
}  // namespace srl::runtime
