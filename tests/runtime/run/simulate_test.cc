#include "runtime/run/simulate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <tuple>

#include "runtime/core/atomic_file.h"
#include "runtime/report/csv_cells.h"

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

std::vector<std::string> Lines(const std::string& text) { return SplitCsvLines(text); }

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
  EXPECT_EQ(csv[0], "step,time_s,rollout,theta,thetadot,action,applied_torque,reward,end_reason");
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

// The fields of each row of trajectory.csv after its header.
std::vector<std::vector<std::string>> Rows(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  const std::vector<std::string> lines = Lines(csv);
  for (size_t i = 1; i < lines.size(); ++i) {
    rows.push_back(SplitCsvCells(lines[i]).value());
  }
  return rows;
}

// Fixed-step RK4 of docs/algorithms.md section 8, written out here rather than taken from
// Pendulum: thetaddot = (g l m sin(theta) + torque - k thetadot) / (m l^2 / 3), the torque held
// over the whole step.
std::pair<double, double> Rk4Step(const PendulumConfig& p, double theta, double thetadot,
                                  double torque_nm, double duration_s, int substeps) {
  const double inertia = p.mass_kg * p.length_m * p.length_m / 3.0;
  auto acceleration = [&](double angle, double rate) {
    return (p.gravity_mps2 * p.length_m * p.mass_kg * std::sin(angle) + torque_nm -
            p.friction_nms * rate) /
           inertia;
  };
  const double h = duration_s / substeps;
  for (int i = 0; i < substeps; ++i) {
    const double k1x = thetadot, k1v = acceleration(theta, thetadot);
    const double k2x = thetadot + h / 2 * k1v,
                 k2v = acceleration(theta + h / 2 * k1x, thetadot + h / 2 * k1v);
    const double k3x = thetadot + h / 2 * k2v,
                 k3v = acceleration(theta + h / 2 * k2x, thetadot + h / 2 * k2v);
    const double k4x = thetadot + h * k3v, k4v = acceleration(theta + h * k3x, thetadot + h * k3v);
    theta += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    thetadot += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  return {theta, thetadot};
}

// Over every pair of rows of one roll-out: the largest difference between the next recorded
// state and an RK4 step from the recorded state under the recorded applied torque. Also counts
// the pairs, the clipped actions, and the pairs that the commanded action alone misses.
struct Rk4Check {
  int pairs = 0, clipped = 0, missed_with_commanded_action = 0;
  double largest_error = 0.0;
};

Rk4Check CheckTrajectoryWithRk4(const PendulumConfig& world, const std::string& csv) {
  const auto rows = Rows(csv);
  Rk4Check check;
  for (size_t i = 0; i + 1 < rows.size(); ++i) {
    EXPECT_EQ(rows[i].size(), 9u);
    if (rows[i].size() != 9u || rows[i][2] != rows[i + 1][2]) continue;  // another roll-out
    const double theta = std::stod(rows[i][3]), thetadot = std::stod(rows[i][4]);
    const double action = std::stod(rows[i][5]), torque = std::stod(rows[i][6]);
    EXPECT_LE(std::abs(action), world.max_torque_nm);
    check.clipped += std::abs(action) == world.max_torque_nm;
    // 500 sub-steps of 0.1 ms: RK4's error (h^4) is far below the recorded 10 digits.
    const auto [next_theta, next_thetadot] =
        Rk4Step(world, theta, thetadot, torque, world.dt_s, 500);
    check.largest_error =
        std::max({check.largest_error, std::abs(next_theta - std::stod(rows[i + 1][3])),
                  std::abs(next_thetadot - std::stod(rows[i + 1][4]))});
    // The noise (std 4.47 N*m) moves thetadot by about 0.27 rad/s over a step.
    const double plain_thetadot = Rk4Step(world, theta, thetadot, action, world.dt_s, 500).second;
    check.missed_with_commanded_action +=
        std::abs(plain_thetadot - std::stod(rows[i + 1][4])) > 1e-3;
    ++check.pairs;
  }
  return check;
}

TEST_F(SimulateTest, AppliedTorqueCarriesEachRowToTheNextUnderAnIndependentRk4) {
  PendulumConfig world;
  world.reset_probability = 0.05;  // some roll-outs end inside the file: rows there are skipped
  SimulateOptions options = Options("rk4");
  options.steps = 120;
  options.amplitude_nm = 40.0;  // beyond max_torque, so clipping happens too
  // With CVODE's default tolerances (rtol 1e-8, atol 1e-10) the two integrators differ by
  // below 1e-6 (7e-7 measured); with tight ones only the 10 printed digits remain (3e-9).
  for (const auto& [rtol, atol, bound] : {std::tuple{1e-8, 1e-10, 1e-5}, {1e-12, 1e-14, 1e-7}}) {
    SCOPED_TRACE(rtol);
    world.rtol = rtol;
    world.atol = atol;
    options.output_dir = (folder_ / ("rk4-" + std::to_string(rtol))).string();
    Simulate(world, CameraConfig{}, options);
    const Rk4Check check = CheckTrajectoryWithRk4(
        world, ReadFile((fs::path(options.output_dir) / "trajectory.csv").string()));
    EXPECT_LT(check.largest_error, bound);
    EXPECT_GT(check.pairs, 100);
    EXPECT_GT(check.clipped, 0);
    EXPECT_GT(check.missed_with_commanded_action, check.pairs * 9 / 10);
  }
}

TEST_F(SimulateTest, AppliedTorqueIsTheClippedActionWithoutControlNoise) {
  PendulumConfig world;
  world.control_noise_nm = 0.0;
  SimulateOptions options = Options("quiet");
  options.amplitude_nm = 40.0;
  Simulate(world, CameraConfig{}, options);
  for (const auto& row :
       Rows(ReadFile((fs::path(options.output_dir) / "trajectory.csv").string()))) {
    ASSERT_EQ(row.size(), 9u);
    EXPECT_EQ(row[5], row[6]);
  }
}

}  // namespace
}  // namespace srl::runtime
