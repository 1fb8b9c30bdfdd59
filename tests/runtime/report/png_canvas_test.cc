#include "runtime/report/png_canvas.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace srl::runtime {
namespace {

cv::Mat Decode(const std::string& png) {
  return cv::imdecode(std::vector<unsigned char>(png.begin(), png.end()), cv::IMREAD_COLOR);
}

TEST(PngCanvasTest, RasterTextSpellsOutWhatTheFontLacks) {
  EXPECT_EQ(RasterText("-12 \u00b1 3"), "-12 +/- 3");
  EXPECT_EQ(RasterText("\u2212\u03c0/2 \u03b8"), "-pi/2 theta");
  EXPECT_EQ(RasterText("a\tb\u00e9"), "a b?");
}

TEST(PngCanvasTest, DrawsAtScaleWithPixelAlignedFills) {
  PngCanvas canvas(50, 20, 2);
  canvas.FillRect(10, 5, 5, 5, {213, 94, 0});
  const cv::Mat image = Decode(canvas.EncodePng());
  ASSERT_EQ(image.cols, 100);
  ASSERT_EQ(image.rows, 40);
  // The rectangle covers pixels [20, 30) x [10, 20) exactly, in BGR.
  EXPECT_EQ(image.at<cv::Vec3b>(10, 20), cv::Vec3b(0, 94, 213));
  EXPECT_EQ(image.at<cv::Vec3b>(19, 29), cv::Vec3b(0, 94, 213));
  EXPECT_EQ(image.at<cv::Vec3b>(20, 29), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(image.at<cv::Vec3b>(19, 30), cv::Vec3b(255, 255, 255));
}

TEST(PngCanvasTest, VerticalTextReadsUpwardsFromItsAnchor) {
  PngCanvas canvas(60, 120, 2);
  canvas.Text({30, 100}, "label", {12, {0, 0, 0}, TextAnchor::kStart, false, true});
  const cv::Mat image = Decode(canvas.EncodePng());
  int top = image.rows, bottom = -1, left = image.cols, right = -1;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      if (image.at<cv::Vec3b>(r, c)[0] < 128) {
        top = std::min(top, r), bottom = std::max(bottom, r);
        left = std::min(left, c), right = std::max(right, c);
      }
    }
  }
  ASSERT_GE(bottom, 0);
  // The text runs upwards from y = 100 (pixel 200, less the font's side bearing) over its
  // width, and stands left of x = 30 (its baseline) by about its cap height.
  EXPECT_NEAR(bottom, 200, 6);
  EXPECT_NEAR(200 - top, RasterTextWidth("label", 12) * 2, 4);
  EXPECT_LE(right, 60 + 1);
  EXPECT_GT(right - left, 10);
  EXPECT_LT(right - left, 24);
}

}  // namespace
}  // namespace srl::runtime
