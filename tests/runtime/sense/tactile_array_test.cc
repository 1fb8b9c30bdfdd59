#include "runtime/sense/tactile_array.h"

#include <gtest/gtest.h>

#include <cmath>

#include "runtime/world/tactile_state.h"

namespace srl::runtime {
namespace {

constexpr double kRadius = 0.0075;

// A tactile state whose 12 contact samples all hold one contact (force on the fingertip,
// contact point relative to the tip-sphere centre) at `time_s`.
Eigen::VectorXd StateWithContact(const Eigen::Vector3d& force, const Eigen::Vector3d& point,
                                 double time_s = 0.0, int samples = 12) {
  Eigen::VectorXd state = Eigen::VectorXd::Zero(tactile::StateSize(samples));
  state[tactile::kTime] = time_s;
  for (int k = 0; k < samples; ++k) {
    const Eigen::Index at = tactile::kHeaderSize + tactile::kSampleSize * k;
    state.segment<3>(at + tactile::kSampleForce) = force;
    state.segment<3>(at + tactile::kSamplePoint) = point;
  }
  return state;
}

TactileArrayConfig NoiseFree() {
  TactileArrayConfig config;
  config.noise_fraction = 0.0;
  config.drift_fraction_per_s = 0.0;
  return config;
}

Eigen::VectorXd FirstSample(const TactileArray& sensor, const Eigen::VectorXd& state) {
  Rng rng(1);
  return sensor.Observe(state, state, rng).head(19);
}

TEST(TactileArrayTest, LayoutIsNineteenUnitDirectionsOnTheTipWithTwoMirrors) {
  const Eigen::Matrix<double, Eigen::Dynamic, 3> d = TactileElectrodeDirections();
  ASSERT_EQ(d.rows(), 19);
  for (int e = 0; e < 19; ++e) {
    EXPECT_NEAR(d.row(e).norm(), 1.0, 1e-12);
    EXPECT_LT(d(e, 2), 0.0);  // lower hemisphere, facing the pole
    for (int axis : {0, 1}) {
      const int m = TactileMirrorElectrode(e, axis);
      EXPECT_EQ(TactileMirrorElectrode(m, axis), e);
      EXPECT_NEAR(d(m, axis), -d(e, axis), 1e-12);
      EXPECT_NEAR(d(m, 1 - axis), d(e, 1 - axis), 1e-12);
    }
  }
  EXPECT_EQ(TactileMirrorElectrode(0, 0), 0);
  EXPECT_EQ(TactileMirrorElectrode(1, 0), 4);  // azimuth 0 <-> 180 deg
}

TEST(TactileArrayTest, ObservationIsSampleMajorWithTheConfiguredSize) {
  const TactileArray sensor(NoiseFree());
  EXPECT_EQ(sensor.observation_size(), 228);
  // Sample 5 presses harder than the others: only its block of 19 changes.
  Eigen::VectorXd state = StateWithContact({0, 0, 1.0}, {0, 0, -kRadius});
  const Eigen::VectorXd base = sensor.Observe(state, state, *std::make_unique<Rng>(1));
  state[tactile::kHeaderSize + tactile::kSampleSize * 5 + 2] = 2.0;
  Rng rng(1);
  const Eigen::VectorXd harder = sensor.Observe(state, state, rng);
  for (int k = 0; k < 12; ++k) {
    const double change = (harder.segment(19 * k, 19) - base.segment(19 * k, 19)).norm();
    if (k == 5) {
      EXPECT_GT(change, 0.05);
    } else {
      EXPECT_EQ(change, 0.0) << k;
    }
  }
}

TEST(TactileArrayTest, NoContactReadsTheBaseline) {
  const TactileArray sensor(NoiseFree());
  const Eigen::VectorXd state = StateWithContact(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_EQ(FirstSample(sensor, state), sensor.baseline());
}

TEST(TactileArrayTest, CentredVerticalPressIsMirrorSymmetric) {
  const TactileArray sensor(NoiseFree());
  const Eigen::VectorXd reading =
      FirstSample(sensor, StateWithContact({0, 0, 1.0}, {0, 0, -kRadius}));
  const Eigen::VectorXd response = reading - sensor.baseline();
  for (int e = 0; e < 19; ++e) {
    for (int axis : {0, 1}) {
      EXPECT_NEAR(response[e], response[TactileMirrorElectrode(e, axis)], 1e-12) << e;
    }
    EXPECT_GT(response[e], 0.0);
  }
  // The electrode under the contact responds most, the outer ring least.
  EXPECT_GT(response[0], response[1]);
  EXPECT_GT(response[1], response[7]);
}

TEST(TactileArrayTest, ShearRaisesTheElectrodesOnItsSide) {
  const TactileArray sensor(NoiseFree());
  const Eigen::Matrix<double, Eigen::Dynamic, 3> d = TactileElectrodeDirections();
  const Eigen::Vector3d point(0, 0, -kRadius);
  const Eigen::VectorXd press = FirstSample(sensor, StateWithContact({0, 0, 1.0}, point));
  for (int axis : {0, 1}) {
    Eigen::Vector3d force(0, 0, 1.0);
    force[axis] = 0.3;
    const Eigen::VectorXd sheared = FirstSample(sensor, StateWithContact(force, point));
    for (int e = 1; e < 19; ++e) {
      if (std::abs(d(e, axis)) < 1e-9) continue;
      if (d(e, axis) > 0) {
        EXPECT_GT(sheared[e], press[e] + 0.005) << "axis " << axis << " electrode " << e;
      } else {
        EXPECT_LT(sheared[e], press[e] - 0.005) << "axis " << axis << " electrode " << e;
      }
    }
  }
}

TEST(TactileArrayTest, TiltedContactMovesTheResponseTowardTheContact) {
  const TactileArray sensor(NoiseFree());
  // Contact 10 deg off the bottom toward +x, pushing along the contact normal.
  const Eigen::Vector3d dir(std::sin(0.1745), 0, -std::cos(0.1745));
  const Eigen::VectorXd r = FirstSample(sensor, StateWithContact(-dir, kRadius * dir));
  EXPECT_GT(r[1], r[4]);  // azimuth 0 (+x) above azimuth 180 deg
}

TEST(TactileArrayTest, NoiseHasTheConfiguredStdAndIsReproducible) {
  TactileArrayConfig config = NoiseFree();
  config.noise_fraction = 0.01;
  const TactileArray noisy(config);
  const TactileArray clean(NoiseFree());
  const Eigen::VectorXd state = StateWithContact({0.1, -0.2, 1.0}, {0, 0, -kRadius});
  const Eigen::VectorXd truth = clean.Observe(state, state, *std::make_unique<Rng>(9));
  Rng rng(42);
  double sum_sq = 0.0;
  constexpr int kRepeats = 20;
  for (int i = 0; i < kRepeats; ++i)
    sum_sq += (noisy.Observe(state, state, rng) - truth).squaredNorm();
  // 4560 squared N(0, 0.01^2) draws: relative std of the variance estimate is 2.1 %.
  EXPECT_NEAR(std::sqrt(sum_sq / (kRepeats * 228)), 0.01, 0.001);
  Rng a(3), b(3);
  EXPECT_EQ(noisy.Observe(state, state, a), noisy.Observe(state, state, b));
}

TEST(TactileArrayTest, DriftGrowsLinearlyWithTime) {
  TactileArrayConfig config = NoiseFree();
  config.drift_fraction_per_s = 0.001;
  const TactileArray sensor(config);
  const Eigen::Vector3d force(0, 0, 1.0), point(0, 0, -kRadius);
  const Eigen::VectorXd at0 = FirstSample(sensor, StateWithContact(force, point, 0.0));
  const Eigen::VectorXd at1 = FirstSample(sensor, StateWithContact(force, point, 1.0));
  const Eigen::VectorXd at2 = FirstSample(sensor, StateWithContact(force, point, 2.0));
  EXPECT_NEAR(((at2 - at0) - 2.0 * (at1 - at0)).norm(), 0.0, 1e-14);
  // One second moves each electrode by 0.001 times a fixed standard normal.
  EXPECT_GT((at1 - at0).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((at1 - at0).cwiseAbs().maxCoeff(), 5e-3);
}

TEST(TactileArrayTest, FewerSamplesAverageTheRecordedOnes) {
  TactileArrayConfig config = NoiseFree();
  config.samples = 6;
  const TactileArray six(config);
  const TactileArray twelve(NoiseFree());
  Eigen::VectorXd state = StateWithContact({0, 0, 1.0}, {0, 0, -kRadius});
  // Recorded samples 0 and 1 differ; the first reading of `six` sees their mean.
  state[tactile::kHeaderSize + 2] = 0.8;
  state[tactile::kHeaderSize + tactile::kSampleSize + 2] = 1.2;
  Rng rng(1);
  EXPECT_EQ(six.observation_size(), 114);
  const Eigen::VectorXd mean_reading =
      FirstSample(twelve, StateWithContact({0, 0, 1.0}, {0, 0, -kRadius}));
  EXPECT_NEAR((six.Observe(state, state, rng).head(19) - mean_reading).norm(), 0.0, 1e-12);
  config.samples = 5;
  const TactileArray five(config);
  EXPECT_THROW(five.Observe(state, state, rng), std::invalid_argument);
  EXPECT_THROW(twelve.Observe(state.head(20), state.head(20), rng), std::invalid_argument);
}

TEST(TactileArrayTest, InvalidConfigurationThrows) {
  TactileArrayConfig config;
  config.electrodes = 18;
  EXPECT_EQ(config.Validate().size(), 1u);
  EXPECT_THROW(TactileArray{config}, std::invalid_argument);
}

}  // namespace
}  // namespace srl::runtime
