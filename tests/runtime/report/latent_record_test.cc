#include "runtime/report/latent_record.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

namespace srl::runtime {
namespace {

LatentRecord Pendulum() {
  LatentRecord record;
  record.state_names = {"theta", "theta_dot"};
  record.latent.resize(3, 2);
  record.latent << 0.1, -1.0 / 3.0, 1e-300, 5e-324, -123456.789, 2.5;
  record.states.resize(3, 2);
  record.states << 3 * std::numbers::pi / 2, 7.0, std::numbers::pi, -7.0, -std::numbers::pi,
      std::numeric_limits<double>::quiet_NaN();
  return record;
}

bool SameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

TEST(LatentRecordTest, CsvHasHeaderAndOneRowPerSample) {
  LatentRecord record;
  record.state_names = {"alpha_deg", "beta_deg"};
  record.latent.resize(2, 3);
  record.latent << 1, 2, 3, 0.5, -0.25, 0;
  record.states.resize(2, 2);
  record.states << 10, -5, 2.5, 0;
  EXPECT_EQ(LatentCsv(record),
            "z1,z2,z3,alpha_deg,beta_deg\n"
            "1,2,3,10,-5\n"
            "0.5,-0.25,0,2.5,0\n");
}

TEST(LatentRecordTest, RoundTripIsBitExact) {
  const LatentRecord record = Pendulum();
  std::string error;
  const std::optional<LatentRecord> back = ParseLatentCsv(LatentCsv(record), &error);
  ASSERT_TRUE(back.has_value()) << error;
  EXPECT_EQ(back->state_names, record.state_names);
  EXPECT_TRUE(SameBits(back->latent, record.latent));
  EXPECT_TRUE(SameBits(back->states, record.states));
}

TEST(LatentRecordTest, NoStateColumnsAndNoRowsAreFine) {
  LatentRecord record;
  record.latent.resize(0, 4);
  record.states.resize(0, 0);
  std::string error;
  const auto back = ParseLatentCsv(LatentCsv(record), &error);
  ASSERT_TRUE(back.has_value()) << error;
  EXPECT_EQ(back->latent.cols(), 4);
  EXPECT_EQ(back->latent.rows(), 0);
}

TEST(LatentRecordTest, MalformedInputNamesTheLine) {
  std::string error;
  EXPECT_FALSE(ParseLatentCsv("", &error).has_value());
  EXPECT_EQ(error, "line 1: empty file, expected a header");
  EXPECT_FALSE(ParseLatentCsv("theta,z1\n", &error).has_value());
  EXPECT_EQ(error, "line 1: header must start with z1");
  EXPECT_FALSE(ParseLatentCsv("z1,,theta\n", &error).has_value());
  EXPECT_EQ(error, "line 1: empty column name 2");
  EXPECT_FALSE(ParseLatentCsv("z1,z2,theta\n1,2,3\n4,5\n", &error).has_value());
  EXPECT_EQ(error, "line 3: 2 cells, expected 3");
  EXPECT_FALSE(ParseLatentCsv("z1,theta\n1,2\n3,x4\n", &error).has_value());
  EXPECT_EQ(error, "line 3: column 2: 'x4' is not a number");
  EXPECT_FALSE(ParseLatentCsv("z1\n1\n\n", &error).has_value());
  EXPECT_EQ(error, "line 3: column 1: '' is not a number");
}

TEST(LatentRecordTest, WriterRejectsInconsistentRecords) {
  LatentRecord record = Pendulum();
  record.state_names.pop_back();
  EXPECT_THROW(LatentCsv(record), std::invalid_argument);
  record = Pendulum();
  record.state_names[1] = "a,b";
  EXPECT_THROW(LatentCsv(record), std::invalid_argument);
}

TEST(LatentRecordTest, ScatterPadsToThreeDimensionsAndWrapsTheta) {
  const LatentScatter scatter = ScatterFromLatent("VAE 2", Pendulum());
  EXPECT_EQ(scatter.title, "VAE 2");
  ASSERT_EQ(scatter.points.rows(), 3);
  ASSERT_EQ(scatter.points.cols(), 3);
  EXPECT_EQ(scatter.points(0, 0), 0.1);
  EXPECT_EQ(scatter.points(2, 1), 2.5);
  EXPECT_EQ(scatter.points.col(2), Eigen::Vector3d::Zero());
  ASSERT_EQ(scatter.colourings.size(), 2u);
  EXPECT_EQ(scatter.colourings[0].first, "theta");
  EXPECT_EQ(scatter.cyclic, (std::vector<bool>{true, false}));
  const Eigen::VectorXd& theta = scatter.colourings[0].second;
  EXPECT_NEAR(theta[0], -std::numbers::pi / 2, 1e-12);  // 3 pi / 2 wraps
  EXPECT_EQ(theta[1], std::numbers::pi);                // pi stays
  EXPECT_EQ(theta[2], std::numbers::pi);                // -pi becomes pi: (-pi, pi]
  const Eigen::VectorXd& speed = scatter.colourings[1].second;
  EXPECT_EQ(speed[0], 7.0);  // theta_dot is a rate, not an angle
  EXPECT_EQ(speed[1], -7.0);
  EXPECT_TRUE(std::isnan(speed[2]));
}

TEST(LatentRecordTest, OnlyNamesEndingInThetaAreWrapped) {
  LatentRecord record;
  record.state_names = {"thetadot", "pole_theta", "alpha_deg"};
  record.latent = Eigen::MatrixXd::Zero(1, 4);
  record.states.resize(1, 3);
  record.states << 4.0, 4.0, 400.0;
  const LatentScatter scatter = ScatterFromLatent("", record);
  EXPECT_EQ(scatter.colourings[0].second[0], 4.0);
  EXPECT_NEAR(scatter.colourings[1].second[0], 4.0 - 2 * std::numbers::pi, 1e-12);
  EXPECT_EQ(scatter.colourings[2].second[0], 400.0);
  EXPECT_EQ(scatter.points.row(0), Eigen::RowVector3d::Zero());  // first three of four dims
}

}  // namespace
}  // namespace srl::runtime
