#include "runtime/report/figures.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "runtime/core/atomic_file.h"
#include "runtime/report/canvas.h"
#include "runtime/report/line_chart.h"
#include "tests/runtime/report/xml_check.h"

namespace srl::runtime {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test, removed afterwards.
class FiguresTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ = fs::temp_directory_path() / ("srl_figures_" + std::string(info->name()));
    fs::remove_all(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string Path(const std::string& name) const { return (folder_ / name).string(); }

  fs::path folder_;
};

cv::Mat Decode(const std::string& bytes, int flags = cv::IMREAD_UNCHANGED) {
  std::vector<unsigned char> buffer(bytes.begin(), bytes.end());
  return cv::imdecode(buffer, flags);
}

int CountPixels(const cv::Mat& bgr, Rgb colour) {
  int count = 0;
  for (int r = 0; r < bgr.rows; ++r) {
    for (int c = 0; c < bgr.cols; ++c) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(r, c);
      count += p[0] == colour.b && p[1] == colour.g && p[2] == colour.r;
    }
  }
  return count;
}

LineChart Chart() {
  LineChart chart;
  chart.title = "Fig. 4 & more";
  chart.series.push_back(
      {"vae5_dyn (5 runs)", {0, 30, 40, 50}, {-98, -75, -55, -40}, {2, 5, 7, 6}});
  chart.series.push_back({"pca20 (5 runs)", {0, 30, 40, 50}, {-97, -85, -70, -66}, {1, 3, 4, 4}});
  return chart;
}

TEST_F(FiguresTest, LineChartPngHasTheSizeAndTheSeriesColours) {
  WriteLineChart(Chart(), Path("curves"));
  const cv::Mat png = Decode(ReadFile(Path("curves.png")), cv::IMREAD_COLOR);
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.cols, static_cast<int>(kLineChartWidth * kChartPngScale));
  EXPECT_EQ(png.rows, static_cast<int>(kLineChartHeight * kChartPngScale));
  EXPECT_GT(CountPixels(png, SeriesPalette()[0]), 100);
  EXPECT_GT(CountPixels(png, SeriesPalette()[1]), 100);
  EXPECT_EQ(CountPixels(png, SeriesPalette()[2]), 0);  // no third series
  EXPECT_LT(CountPixels(png, {255, 255, 255}), png.rows * png.cols);
  EXPECT_EQ(testing::XmlProblem(ReadFile(Path("curves.svg"))), "");
}

TEST_F(FiguresTest, SameChartGivesTheSameBytes) {
  WriteLineChart(Chart(), Path("a"));
  WriteLineChart(Chart(), Path("b"));
  EXPECT_EQ(ReadFile(Path("a.svg")), ReadFile(Path("b.svg")));
  EXPECT_EQ(ReadFile(Path("a.png")), ReadFile(Path("b.png")));
}

LatentScatter Scatter(int n) {
  LatentScatter scatter;
  scatter.title = "VAE 3 <dyn>";
  scatter.points.resize(n, 3);
  Eigen::VectorXd angle(n), speed(n);
  for (int i = 0; i < n; ++i) {
    const double t = 0.1 * i;
    scatter.points.row(i) << std::cos(t), std::sin(t), 0.01 * i;
    angle[i] = t;
    speed[i] = -t;
  }
  scatter.colourings = {{"theta", angle}, {"theta_dot", speed}};
  return scatter;
}

TEST_F(FiguresTest, LatentScattersDrawOnePanelPerColouringAndRowPerScatter) {
  WriteLatentScatter(Scatter(60), Path("one"));
  WriteLatentScatters({Scatter(60), Scatter(30)}, Path("two"));
  const cv::Mat one = Decode(ReadFile(Path("one.png")), cv::IMREAD_COLOR);
  const cv::Mat two = Decode(ReadFile(Path("two.png")), cv::IMREAD_COLOR);
  ASSERT_FALSE(one.empty());
  EXPECT_EQ(two.cols, one.cols);
  EXPECT_EQ(two.rows, 2 * one.rows);
  EXPECT_GT(one.cols, one.rows);  // two panels side by side
  // The ends of the colour map appear: the points' extremes and the colour bar.
  EXPECT_GT(CountPixels(one, Viridis(0)), 20);
  EXPECT_GT(CountPixels(one, Viridis(1)), 20);
  const std::string svg = ReadFile(Path("two.svg"));
  EXPECT_EQ(testing::XmlProblem(svg), "");
  EXPECT_NE(svg.find("VAE 3 &lt;dyn&gt;"), std::string::npos);
  EXPECT_NE(svg.find(">theta_dot</text>"), std::string::npos);
  WriteLatentScatter(Scatter(60), Path("again"));
  EXPECT_EQ(ReadFile(Path("again.svg")), ReadFile(Path("one.svg")));
  EXPECT_EQ(ReadFile(Path("again.png")), ReadFile(Path("one.png")));
}

TEST_F(FiguresTest, ScatterWithWrongShapesIsRejected) {
  LatentScatter bad = Scatter(10);
  bad.colourings[0].second.resize(9);
  EXPECT_THROW(WriteLatentScatter(bad, Path("bad")), std::invalid_argument);
  EXPECT_THROW(WriteLatentScatters({}, Path("none")), std::invalid_argument);
}

Image Filled(int rows, int cols, double first, double step) {
  Image image;
  image.pixels.resize(rows, cols);
  for (int i = 0; i < rows * cols; ++i) image.pixels.data()[i] = first + step * i;
  return image;
}

TEST_F(FiguresTest, ReconstructionGridPutsInputsAboveReconstructions) {
  const std::vector<Image> inputs = {Filled(2, 3, 0.0, 0.2), Filled(2, 3, 1.0, 0.0)};
  const std::vector<Image> outputs = {Filled(2, 3, 0.5, 0.0), Filled(2, 3, -1.0, 0.0)};
  ReconstructionGridOptions options;
  options.upscale = 2;
  WriteReconstructionGrid(inputs, outputs, Path("grid.png"), options);
  const cv::Mat grid = Decode(ReadFile(Path("grid.png")));
  ASSERT_EQ(grid.type(), CV_8UC1);
  // Two rows of 4-pixel cells, three columns of 6-pixel cells... with 2-pixel separators.
  EXPECT_EQ(grid.rows, 2 * 4 + 3 * 2);
  EXPECT_EQ(grid.cols, 2 * 6 + 3 * 2);
  EXPECT_EQ(grid.at<unsigned char>(0, 0), 200);   // separator
  EXPECT_EQ(grid.at<unsigned char>(2, 2), 0);     // input 0, pixel (0, 0) = 0
  EXPECT_EQ(grid.at<unsigned char>(3, 3), 0);     // same pixel, upscaled
  EXPECT_EQ(grid.at<unsigned char>(2, 4), 51);    // pixel (0, 1) = 0.2
  EXPECT_EQ(grid.at<unsigned char>(4, 4), 204);   // pixel (1, 1) = 0.2 * 4 = 0.8
  EXPECT_EQ(grid.at<unsigned char>(2, 10), 255);  // input 1
  EXPECT_EQ(grid.at<unsigned char>(8, 2), 128);   // reconstruction 0 = 0.5
  EXPECT_EQ(grid.at<unsigned char>(8, 10), 0);    // reconstruction 1 clamped
  options.is_signed = true;
  WriteReconstructionGrid(inputs, outputs, Path("signed.png"), options);
  const cv::Mat signed_grid = Decode(ReadFile(Path("signed.png")));
  EXPECT_EQ(signed_grid.at<unsigned char>(2, 2), 128);  // 0 -> mid-grey
  EXPECT_EQ(signed_grid.at<unsigned char>(8, 10), 0);   // -1 -> black
}

TEST_F(FiguresTest, ReconstructionGridFromFlatRowsMatchesImages) {
  Eigen::MatrixXd flat(2, 6);
  flat << 0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1, 1, 1, 1, 1, 1;
  Eigen::MatrixXd reconstructed = Eigen::MatrixXd::Constant(2, 6, 0.5);
  WriteReconstructionGrid(flat, reconstructed, 3, 2, Path("flat.png"), {.upscale = 2});
  WriteReconstructionGrid({Filled(2, 3, 0.0, 0.2), Filled(2, 3, 1.0, 0.0)},
                          {Filled(2, 3, 0.5, 0.0), Filled(2, 3, 0.5, 0.0)}, Path("images.png"),
                          {.upscale = 2});
  EXPECT_EQ(ReadFile(Path("flat.png")), ReadFile(Path("images.png")));
  EXPECT_THROW(WriteReconstructionGrid(flat, reconstructed, 4, 2, Path("x.png")),
               std::invalid_argument);
  EXPECT_THROW(WriteReconstructionGrid(std::vector<Image>{}, {}, Path("x.png")),
               std::invalid_argument);
  EXPECT_THROW(WriteReconstructionGrid({Filled(2, 3, 0, 0)}, {Filled(3, 2, 0, 0)}, Path("x.png")),
               std::invalid_argument);
}

}  // namespace
}  // namespace srl::runtime
