#include "runtime/report/scatter3d.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "runtime/report/png_canvas.h"
#include "runtime/report/svg_canvas.h"

namespace srl::runtime {
namespace {

constexpr double kTolerance = 1e-9;

TEST(ScatterProjectionTest, FrontViewMapsSecondAxisRightAndThirdUp) {
  // Looking along the first axis: it collapses into depth.
  const ScatterProjection projection({0, 0, 0}, {2, 4, 6}, {100, 50}, 40, 30, ScatterView{0, 0});
  EXPECT_NEAR(projection.scale(), 30, kTolerance);  // the unit cube's half-extent is 1 each way
  const Point centre = projection.Project({1, 2, 3});
  EXPECT_NEAR(centre.x, 100, kTolerance);
  EXPECT_NEAR(centre.y, 50, kTolerance);
  const Point right = projection.Project({1, 4, 3});
  EXPECT_NEAR(right.x, 130, kTolerance);
  EXPECT_NEAR(right.y, 50, kTolerance);
  const Point top = projection.Project({1, 2, 6});
  EXPECT_NEAR(top.x, 100, kTolerance);
  EXPECT_NEAR(top.y, 20, kTolerance);
  const Point corner = projection.Project({0, 0, 0});
  EXPECT_NEAR(corner.x, 70, kTolerance);
  EXPECT_NEAR(corner.y, 80, kTolerance);
  EXPECT_NEAR(projection.Depth({2, 2, 3}), 1, kTolerance);
  EXPECT_NEAR(projection.Depth({0, 2, 3}), -1, kTolerance);
}

TEST(ScatterProjectionTest, DefaultObliqueViewMatchesTheRotationByHand) {
  const double a = -60 * std::numbers::pi / 180, e = 25 * std::numbers::pi / 180;
  // Half-extents of the projected cube: |r . corner| and |u . corner| at their largest.
  const double extent_x = std::abs(std::sin(a)) + std::abs(std::cos(a));
  const double extent_y =
      std::sin(e) * (std::abs(std::cos(a)) + std::abs(std::sin(a))) + std::cos(e);
  const ScatterProjection projection({-1, -1, -1}, {1, 1, 1}, {200, 150}, 100, 100);
  const double scale = std::min(100 / extent_x, 100 / extent_y);
  EXPECT_NEAR(projection.scale(), scale, kTolerance);
  const Point up = projection.Project({0, 0, 1});
  EXPECT_NEAR(up.x, 200, kTolerance);
  EXPECT_NEAR(up.y, 150 - scale * std::cos(e), kTolerance);
  const Point x_end = projection.Project({1, 0, 0});
  EXPECT_NEAR(x_end.x, 200 + scale * -std::sin(a), kTolerance);               // 0.866 scale right
  EXPECT_NEAR(x_end.y, 150 + scale * std::sin(e) * std::cos(a), kTolerance);  // and lower
  const Point y_end = projection.Project({0, 1, 0});
  EXPECT_NEAR(y_end.x, 200 + scale * std::cos(a), kTolerance);
  EXPECT_NEAR(y_end.y, 150 + scale * std::sin(e) * std::sin(a), kTolerance);  // higher
  // The viewer sits on the +x, -y, +z side.
  EXPECT_GT(projection.Depth({1, -1, 1}), projection.Depth({-1, 1, -1}));
  EXPECT_NEAR(projection.Depth({1, -1, 1}), std::cos(e) * (std::cos(a) - std::sin(a)) + std::sin(e),
              kTolerance);
}

TEST(ScatterProjectionTest, CubeCoordinatesRoundTrip) {
  const ScatterProjection projection({-3, 0, 10}, {1, 0.5, 20}, {0, 0}, 50, 50);
  const Eigen::Vector3d p = projection.FromCube({0.5, -1, 1});
  EXPECT_NEAR(p[0], 0, kTolerance);
  EXPECT_NEAR(p[1], 0, kTolerance);
  EXPECT_NEAR(p[2], 20, kTolerance);
}

TEST(DataBoxTest, FiniteExtentsWithFlatAxesWidened) {
  Eigen::MatrixXd points(3, 3);
  points << 1, 5, 0, -2, 7, 0, NAN, 100, 0;
  Eigen::Vector3d low, high;
  DataBox(points, low, high);
  EXPECT_EQ(low, Eigen::Vector3d(-2, 5, -0.5));
  EXPECT_EQ(high, Eigen::Vector3d(1, 7, 0.5));
}

TEST(ScatterPanelTest, PointsArePaintedFarToNearInTheirColours) {
  Eigen::MatrixXd points(2, 3);
  points << 0, 0, 0, 2, 2, 2;
  SvgCanvas canvas(400, 300);
  DrawScatterPanel(points, Eigen::Vector2d(0, 1), "c", "", 0, 0, 400, 300, canvas);
  const std::string svg = canvas.Finish();
  // Far point (0, 0, 0) first, in the colour of value 0; near point (2, 2, 2) last.
  const size_t far = svg.find("<circle");
  ASSERT_NE(far, std::string::npos);
  EXPECT_NE(svg.find("fill=\"#440154\"", far), std::string::npos);
  EXPECT_LT(svg.find("#440154\"/>", far), svg.find("#fde725\"/>", far));
  EXPECT_THROW(DrawScatterPanel(points, Eigen::Vector3d(0, 1, 2), "c", "", 0, 0, 400, 300, canvas),
               std::invalid_argument);
}

TEST(ColourMapTest, CyclicMapClosesOnItself) {
  EXPECT_EQ(CyclicColour(0), CyclicColour(1));
  EXPECT_EQ(CyclicColour(0.25), CyclicColour(1.25));
  EXPECT_EQ(CyclicColour(-0.25), CyclicColour(0.75));
  EXPECT_EQ(CyclicColour(0.5), (Rgb{195, 190, 200}));  // angle 0: light grey, not white
  EXPECT_EQ(Viridis(0), (Rgb{68, 1, 84}));
  EXPECT_EQ(Viridis(2), (Rgb{253, 231, 37}));  // clamped
}

TEST(ScatterPanelTest, CyclicColouringGivesMinusPiAndPiOneColour) {
  Eigen::MatrixXd points(3, 3);
  points << 0, 0, 0, 1, 1, 1, 2, 0, 1;
  const Eigen::Vector3d angle(-std::numbers::pi, std::numbers::pi, 0);
  SvgCanvas canvas(400, 300);
  DrawScatterPanel(points, angle, "theta", "", 0, 0, 400, 300, canvas, true);
  const std::string svg = canvas.Finish();
  const std::string dark = "fill=\"#2f1e3e\"/>";  // CyclicColour(0)
  size_t circles_in_dark = 0;
  for (size_t at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) {
    circles_in_dark += svg.compare(svg.find("fill=", at), dark.size(), dark) == 0;
  }
  EXPECT_EQ(circles_in_dark, 2u);
  EXPECT_NE(svg.find("fill=\"#c3bec8\"/>"), std::string::npos);      // angle 0
  EXPECT_NE(svg.find(">\u2212\u03c0/2</text>"), std::string::npos);  // bar ticks in pi
}

TEST(ScatterPanelTest, PngPointsSitAtTheirProjectedPixels) {
  Eigen::MatrixXd points(3, 3);
  points << 0, 0, 0, 1, 1, 1, 0.5, 0.2, 0.9;
  const Eigen::Vector3d colour(0, 1, 0.5);  // the last point in Viridis(0.5), a colour-map stop
  constexpr double kScale = 2;
  PngCanvas canvas(400, 300, kScale);
  DrawScatterPanel(points, colour, "c", "title", 0, 0, 400, 300, canvas);
  const std::string png = canvas.EncodePng();
  const cv::Mat image =
      cv::imdecode(std::vector<unsigned char>(png.begin(), png.end()), cv::IMREAD_COLOR);
  ASSERT_EQ(image.cols, 800);
  const Rgb target = Viridis(0.5);
  double sum_x = 0, sum_y = 0;
  int count = 0;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      const cv::Vec3b p = image.at<cv::Vec3b>(r, c);
      if (p[0] == target.b && p[1] == target.g && p[2] == target.r) {
        sum_x += c + 0.5;  // pixel centres
        sum_y += r + 0.5;
        ++count;
      }
    }
  }
  ASSERT_GT(count, 10);  // a disc of radius 1.7 units = 3.4 pixels
  ASSERT_LT(count, 60);  // and nothing else in that colour
  const Point expected =
      PanelProjection(points, true, true, 0, 0, 400, 300).Project(points.row(2).transpose());
  EXPECT_NEAR(sum_x / count, expected.x * kScale, 0.75);
  EXPECT_NEAR(sum_y / count, expected.y * kScale, 0.75);
}

}  // namespace
}  // namespace srl::runtime
