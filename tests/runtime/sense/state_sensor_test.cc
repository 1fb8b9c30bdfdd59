#include "runtime/sense/state_sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace srl::runtime {
namespace {

TEST(StateSensorTest, ObservesCosSinAndVelocity) {
  const StateSensor sensor;
  EXPECT_EQ(sensor.observation_size(), 3);
  Rng rng(3);
  const Eigen::VectorXd hanging =
      sensor.Observe(Eigen::Vector2d(std::numbers::pi, -1.5), Eigen::Vector2d(0.0, 0.0), rng);
  EXPECT_NEAR(hanging[0], -1.0, 1e-15);
  EXPECT_NEAR(hanging[1], 0.0, 1e-15);
  EXPECT_EQ(hanging[2], -1.5);
  // Whole turns do not change the observation: it is continuous across the wrap.
  const Eigen::VectorXd a = sensor.Observe(Eigen::Vector2d(0.7, 2.0), Eigen::Vector2d(0, 0), rng);
  const Eigen::VectorXd b = sensor.Observe(Eigen::Vector2d(0.7 + 4.0 * std::numbers::pi, 2.0),
                                           Eigen::Vector2d(0, 0), rng);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_EQ(a, Eigen::Vector3d(std::cos(0.7), std::sin(0.7), 2.0));
  EXPECT_EQ(rng(), Rng(3)());  // draws nothing
}

TEST(StateSensorTest, RejectsStatesOfOtherSizes) {
  const StateSensor sensor;
  Rng rng(1);
  EXPECT_THROW(sensor.Observe(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0), rng),
               std::invalid_argument);
}

}  // namespace
}  // namespace srl::runtime
