#include "runtime/sense/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

namespace srl::runtime {
namespace {

constexpr double kPi = std::numbers::pi;

// Centroid and per-axis standard deviation of an image's intensity (pixel units).
struct Moments {
  double mean_x = 0, mean_y = 0, std_x = 0, std_y = 0;
};
Moments ImageMoments(const Image& image) {
  double total = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
  for (int r = 0; r < image.rows(); ++r) {
    for (int c = 0; c < image.cols(); ++c) {
      const double w = image.pixels(r, c);
      const double x = c + 0.5, y = r + 0.5;
      total += w;
      sx += w * x;
      sy += w * y;
      sxx += w * x * x;
      syy += w * y * y;
    }
  }
  Moments m;
  m.mean_x = sx / total;
  m.mean_y = sy / total;
  m.std_x = std::sqrt(sxx / total - m.mean_x * m.mean_x);
  m.std_y = std::sqrt(syy / total - m.mean_y * m.mean_y);
  return m;
}

TEST(CameraTest, HangingRodPointsDownFromTheCentre) {
  const CameraConfig config;
  for (const Image& image : {RenderPendulumAnalytic(config, kPi), RenderPendulum(config, kPi)}) {
    const Moments m = ImageMoments(image);
    EXPECT_NEAR(m.mean_x, 10.0, 0.01);  // the drawn route is symmetric up to anti-aliasing
    EXPECT_GT(m.mean_y, 12.0);          // below the centre row (rows grow downwards)
    // Brightest pixel at the rod's middle, 4 pixels below the pivot.
    Eigen::Index r, c;
    image.pixels.maxCoeff(&r, &c);
    EXPECT_TRUE(c == 9 || c == 10);
    EXPECT_TRUE(r == 13 || r == 14);
  }
  const Moments up = ImageMoments(RenderPendulumAnalytic(config, 0.0));
  EXPECT_LT(up.mean_y, 8.0);
}

TEST(CameraTest, IntensitiesLieInUnitIntervalAndNearlyReachOne) {
  const CameraConfig config;
  double max_analytic = 0.0;
  for (int k = 0; k < 64; ++k) {
    const double theta = 2.0 * kPi * k / 64;
    const Image analytic = RenderPendulumAnalytic(config, theta);
    EXPECT_GE(analytic.pixels.minCoeff(), 0.0);
    EXPECT_LE(analytic.pixels.maxCoeff(), 1.0);
    max_analytic = std::max(max_analytic, analytic.pixels.maxCoeff());
  }
  EXPECT_GT(max_analytic, 0.98);
}

TEST(CameraTest, OpenCvAndAnalyticRenderersAgree) {
  const CameraConfig config;
  double worst = 0.0;
  for (int k = 0; k < 24; ++k) {
    const double theta = -kPi + 2.0 * kPi * (k + 0.37) / 24;
    const Image drawn = RenderPendulum(config, theta);
    const Image closed = RenderPendulumAnalytic(config, theta);
    worst = std::max(worst, (drawn.pixels - closed.pixels).abs().maxCoeff());
    EXPECT_GE(drawn.pixels.minCoeff(), 0.0);
    EXPECT_LE(drawn.pixels.maxCoeff(), 1.0);
  }
  EXPECT_LT(worst, 0.02);
}

TEST(CameraTest, MirroredAngleGivesMirroredImage) {
  const CameraConfig config;
  for (double theta : {0.3, 1.2, 2.5, kPi}) {
    const Image right = RenderPendulumAnalytic(config, theta);
    const Image left = RenderPendulumAnalytic(config, -theta);
    EXPECT_LT((right.pixels - left.pixels.rowwise().reverse()).abs().maxCoeff(), 1e-12);
  }
  // Upside down: theta and pi - theta mirror top to bottom.
  const Image a = RenderPendulumAnalytic(config, 0.4);
  const Image b = RenderPendulumAnalytic(config, kPi - 0.4);
  EXPECT_LT((a.pixels - b.pixels.colwise().reverse()).abs().maxCoeff(), 1e-12);
}

TEST(CameraTest, BlurOfAShortRodHasTheConfiguredStd) {
  // 60 x 60 pixels, std 3 px: the image spans +-10 std, so truncation is negligible.
  CameraConfig config;
  config.resolution_rows = config.resolution_cols = 60;
  config.blur_fraction = 0.05;
  config.rod_length_fraction = 1e-4;
  const Moments closed = ImageMoments(RenderPendulumAnalytic(config, 0.0));
  EXPECT_NEAR(closed.std_x, 3.0, 3e-4);
  EXPECT_NEAR(closed.std_y, 3.0, 3e-4);
  EXPECT_NEAR(closed.mean_x, 30.0, 1e-9);
  // The drawn route adds the variance of the drawn square (one output pixel) and of the
  // area-resize box, 1/12 px^2 each, to the blur's 9 px^2.
  config.supersample = 4;
  const Moments drawn = ImageMoments(RenderPendulum(config, 0.0));
  const double expected = std::sqrt(9.0 + 2.0 / 12.0);
  EXPECT_NEAR(drawn.std_x, expected, 0.01 * expected);
  EXPECT_NEAR(drawn.std_y, expected, 0.01 * expected);
}

TEST(CameraTest, ObservationStacksImageAndDifference) {
  const Camera camera{CameraConfig{}};
  ASSERT_EQ(camera.observation_size(), 800);
  Rng rng(7);
  Eigen::Vector2d now(2.0, 1.0), before(1.8, 1.0);
  const Eigen::VectorXd obs = camera.Observe(now, before, rng);
  const Eigen::VectorXd image_now = RenderPendulumAnalytic(CameraConfig{}, 2.0).Flatten();
  const Eigen::VectorXd image_before = RenderPendulumAnalytic(CameraConfig{}, 1.8).Flatten();
  EXPECT_EQ(obs.head(400), image_now);
  EXPECT_EQ(obs.tail(400), image_now - image_before);
  EXPECT_EQ(camera.ImagePart(obs).pixels(13, 4), obs[13 * 20 + 4]);
  EXPECT_EQ(camera.DifferencePart(obs).Flatten(), obs.tail(400));
  // An unchanged state gives an exactly zero difference image.
  const Eigen::VectorXd still = camera.Observe(now, now, rng);
  EXPECT_EQ(still.tail(400).cwiseAbs().maxCoeff(), 0.0);
  // Noise-free observation draws nothing.
  EXPECT_EQ(rng(), Rng(7)());
}

TEST(CameraTest, WithoutDifferenceObservesOnlyTheImage) {
  CameraConfig config;
  config.difference = false;
  const Camera camera(config);
  Rng rng(1);
  EXPECT_EQ(camera.observation_size(), 400);
  EXPECT_EQ(camera.Observe(Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(0.0, 0.0), rng).size(), 400);
}

TEST(CameraTest, PixelNoiseHasConfiguredMeanAndStd) {
  CameraConfig config;
  config.pixel_noise_fraction = 0.01;
  const Camera camera(config);
  Rng rng(2016);
  const Eigen::VectorXd clean = RenderPendulumAnalytic(config, 1.0).Flatten();
  const Eigen::Vector2d state(1.0, 0.0);
  // 100 observations x 400 pixels = 40000 noise draws per block.
  double sum = 0.0, sum_sq = 0.0, diff_sum_sq = 0.0;
  const int repeats = 100;
  for (int k = 0; k < repeats; ++k) {
    const Eigen::VectorXd obs = camera.Observe(state, state, rng);
    const Eigen::VectorXd noise = obs.head(400) - clean;
    sum += noise.sum();
    sum_sq += noise.squaredNorm();
    diff_sum_sq += obs.tail(400).squaredNorm();
  }
  const double n = repeats * 400.0;
  const double mean = sum / n;
  const double std = std::sqrt(sum_sq / n - mean * mean);
  // Standard error of the mean 0.01 / 200 = 5e-5; of the std about 0.01 / 283 = 3.5e-5.
  EXPECT_NEAR(mean, 0.0, 2.5e-4);
  EXPECT_NEAR(std, 0.01, 2e-4);
  // The two images carry independent noise, so the difference has std 0.01 sqrt(2).
  EXPECT_NEAR(std::sqrt(diff_sum_sq / n), 0.01 * std::sqrt(2.0), 3e-4);
}

TEST(CameraTest, SameSeedGivesIdenticalObservations) {
  CameraConfig config;
  config.pixel_noise_fraction = 0.05;
  const Camera camera(config);
  Rng a(99), b(99), c(100);
  const Eigen::Vector2d now(0.5, 0.0), before(0.4, 0.0);
  const Eigen::VectorXd first = camera.Observe(now, before, a);
  EXPECT_EQ(first, camera.Observe(now, before, b));
  EXPECT_NE(first, camera.Observe(now, before, c));
}

// The closed form pixel by pixel with the scalar exp and erfc, as documented in camera.h.
Image ScalarClosedForm(const CameraConfig& config, double theta) {
  const int rows = config.resolution_rows, cols = config.resolution_cols;
  const double sigma = config.blur_fraction * cols;
  const double length = config.rod_length_fraction * cols;
  auto phi = [](double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); };
  Image image;
  image.pixels.resize(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double x = (c + 0.5) - 0.5 * cols, y = 0.5 * rows - (r + 0.5);
      const double u = x * std::sin(theta) + y * std::cos(theta);
      const double v = x * std::cos(theta) - y * std::sin(theta);
      image.pixels(r, c) = std::exp(-0.5 * v * v / (sigma * sigma)) *
                           (phi((length - u) / sigma) - phi(-u / sigma)) /
                           PendulumImageScale(config);
    }
  }
  return image;
}

TEST(CameraTest, VectorisedClosedFormMatchesTheScalarFormula) {
  // Sizes around the renderer's batch of 64 pixels, and one too large for the image cache.
  for (const auto& [rows, cols] : {std::pair{20, 20}, {7, 13}, {1, 1}, {8, 8}, {60, 50}}) {
    CameraConfig config;
    config.resolution_rows = rows;
    config.resolution_cols = cols;
    const Camera camera(config);
    for (const double theta : {0.0, 0.3, kPi, -2.0, 40.0}) {
      const Image expected = ScalarClosedForm(config, theta);
      const Image image = RenderPendulumAnalytic(config, theta);
      EXPECT_LT((image.pixels - expected.pixels).abs().maxCoeff(), 1e-14)
          << rows << " x " << cols << " at " << theta;
      Rng rng(1);
      EXPECT_EQ(camera.Observe(Eigen::Vector2d(theta, 0.0), Eigen::Vector2d(theta, 0.0), rng)
                    .head(rows * cols),
                image.Flatten());
    }
  }
}

TEST(CameraTest, ObservationsDoNotDependOnTheImageCache) {
  CameraConfig config;
  config.pixel_noise_fraction = 0.02;
  const Camera camera(config);
  CameraConfig blurrier = config;
  blurrier.blur_fraction = 0.3;  // same angles, another picture
  const Camera other(blurrier);
  CameraConfig drawn = config;
  drawn.renderer = CameraRenderer::kOpenCv;
  drawn.supersample = 2;
  drawn.pixel_noise_fraction = 0.0;
  const Camera opencv(drawn);
  // A roll-out's observations: each step compares the new angle with the previous one.
  auto observe = [](const Camera& c, int steps, double offset) {
    Rng rng(3);
    std::vector<Eigen::VectorXd> out;
    for (int k = 0; k < steps; ++k) {
      out.push_back(c.Observe(Eigen::Vector2d(offset + 0.01 * (k + 1), 0.0),
                              Eigen::Vector2d(offset + 0.01 * k, 0.0), rng));
    }
    return out;
  };
  std::vector<Eigen::VectorXd> fresh;
  std::thread([&] { fresh = observe(camera, 40, 1.0); }).join();  // a thread's empty cache
  observe(other, 40, 1.0);
  observe(opencv, 40, 1.0);
  observe(camera, 1000, -5.0);  // fills every slot with other angles
  EXPECT_EQ(observe(camera, 40, 1.0), fresh);
  observe(other, 40, 1.0);
  EXPECT_EQ(observe(camera, 40, 1.0), fresh);
  // The OpenCV route's cached images are its renderings.
  const Eigen::VectorXd last = observe(opencv, 3, 1.0).back();
  const Eigen::VectorXd now = RenderPendulum(drawn, 1.0 + 0.01 * 3).Flatten();
  EXPECT_EQ(last.head(400), now);
  EXPECT_EQ(last.tail(400), now - RenderPendulum(drawn, 1.0 + 0.01 * 2).Flatten());
}

TEST(CameraTest, InvalidConfigurationIsRejected) {
  CameraConfig config;
  config.blur_fraction = 0.0;
  config.supersample = 0;
  EXPECT_EQ(config.Validate().size(), 2u);
  EXPECT_THROW(Camera{config}, std::invalid_argument);
  EXPECT_THROW(RenderPendulumAnalytic(config, 0.0), std::invalid_argument);
  EXPECT_TRUE(CameraConfig{}.Validate().empty());
}

}  // namespace
}  // namespace srl::runtime
