#include "runtime/run/simulate_tactile.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "runtime/core/atomic_file.h"
#include "runtime/report/csv_cells.h"

namespace srl::runtime {
namespace {

namespace fs = std::filesystem;

class SimulateTactileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("srl-simulate-tactile-" + std::to_string(::getpid()));
    fs::remove_all(folder_);
    world_.reset_probability = 0.0;  // one roll-out
  }
  void TearDown() override { fs::remove_all(folder_); }

  SimulateSummary Run(SimulatePolicy policy, int steps) {
    TactileSimulateOptions options;
    options.policy = policy;
    options.steps = steps;
    options.output_dir = folder_.string();
    return SimulateTactile(world_, TactileArrayConfig{}, options);
  }

  // Column `name` of trajectory.csv.
  std::vector<double> Column(const std::string& name) {
    const std::vector<std::string> lines =
        SplitCsvLines(ReadFile((folder_ / "trajectory.csv").string()));
    const std::vector<std::string> header = SplitCsvCells(lines.at(0)).value();
    const size_t wanted = std::find(header.begin(), header.end(), name) - header.begin();
    std::vector<double> values;
    for (size_t i = 1; i < lines.size(); ++i)
      values.push_back(std::stod(SplitCsvCells(lines[i]).value().at(wanted)));
    return values;
  }

  TactileConfig world_;
  fs::path folder_;
};

TEST_F(SimulateTactileTest, WritesTrajectoryFramesAndReadings) {
  const SimulateSummary summary = Run(SimulatePolicy::kZero, 8);
  EXPECT_EQ(summary.steps, 8);
  EXPECT_EQ(summary.rollouts, 1);
  ASSERT_EQ(summary.files.size(), 1u + 8u + 1u);
  EXPECT_EQ(Column("alpha_deg").size(), 8u);
  const cv::Mat frame = cv::imread((folder_ / "frames" / "frame-0007.png").string());
  ASSERT_FALSE(frame.empty());
  EXPECT_EQ(frame.cols, 2 * 192);  // two views of 80 mm at 360 px per 150 mm
  const cv::Mat readings = cv::imread((folder_ / "electrodes.png").string());
  ASSERT_FALSE(readings.empty());
  EXPECT_EQ(readings.rows, 19 * 10);     // one band per electrode
  EXPECT_EQ(readings.cols, 8 * 12 * 2);  // one column per sample
}

TEST_F(SimulateTactileTest, ConstantPolicyMovesTheFingerAlongX) {
  Run(SimulatePolicy::kConstant, 12);
  const std::vector<double> x = Column("finger_x_mm");
  const std::vector<double> action = Column("action_x_mm");
  EXPECT_DOUBLE_EQ(action.front(), 1.0);  // max_increment, 1 mm
  EXPECT_GT(x.back() - x.front(), 3.0);   // the servo follows the target, 1 mm per step
}

TEST_F(SimulateTactileTest, InvalidOptionsAreRejected) {
  TactileSimulateOptions options;
  options.steps = 0;
  options.output_dir = folder_.string();
  EXPECT_THROW(SimulateTactile(world_, TactileArrayConfig{}, options), std::invalid_argument);
}

}  // namespace
}  // namespace srl::runtime
