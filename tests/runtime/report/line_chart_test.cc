#include "runtime/report/line_chart.h"

#include <gtest/gtest.h>

#include <cmath>

#include "runtime/report/svg_canvas.h"
#include "tests/runtime/report/xml_check.h"

namespace srl::runtime {
namespace {

std::vector<double> Values(const AxisTicks& ticks) { return ticks.values; }

TEST(NiceTicksTest, StepsAreOneTwoFiveTimesAPowerOfTen) {
  EXPECT_EQ(Values(NiceTicks(0, 10)), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(NiceTicks(0, 10).step, 2);
  EXPECT_EQ(NiceTicks(0, 10).decimals, 0);

  const AxisTicks rewards = NiceTicks(-104.3, -13.7);  // span 90.6 / 6 = 15.1 -> 20
  EXPECT_EQ(rewards.step, 20);
  EXPECT_EQ(Values(rewards), (std::vector<double>{-100, -80, -60, -40, -20}));

  const AxisTicks small = NiceTicks(0.013, 0.047);  // 0.034 / 6 = 0.0057 -> 0.005
  EXPECT_DOUBLE_EQ(small.step, 0.005);
  EXPECT_EQ(small.decimals, 3);
  ASSERT_EQ(small.values.size(), 7u);
  EXPECT_DOUBLE_EQ(small.values.front(), 0.015);
  EXPECT_DOUBLE_EQ(small.values.back(), 0.045);

  const AxisTicks rollouts = NiceTicks(-6.6, 226.6);  // 38.9 -> 50
  EXPECT_EQ(Values(rollouts), (std::vector<double>{0, 50, 100, 150, 200}));

  const AxisTicks large = NiceTicks(0, 12000);  // 2000
  EXPECT_EQ(large.step, 2000);
  EXPECT_EQ(large.values.size(), 7u);
}

TEST(NiceTicksTest, TicksStayInsideTheRangeAndIncludeZeroExactly) {
  for (auto [low, high] : {std::pair{-0.3, 0.7}, std::pair{-1e-3, 2e-3}, std::pair{-7.0, 3.0}}) {
    const AxisTicks ticks = NiceTicks(low, high);
    ASSERT_GE(ticks.values.size(), 2u);
    for (double v : ticks.values) {
      EXPECT_GE(v, low);
      EXPECT_LE(v, high);
      const double multiple = v / ticks.step;
      EXPECT_NEAR(multiple, std::round(multiple), 1e-9);
    }
    EXPECT_NE(std::find(ticks.values.begin(), ticks.values.end(), 0.0), ticks.values.end());
  }
}

TEST(NiceTicksTest, DegenerateRangeGivesOneTick) {
  EXPECT_EQ(Values(NiceTicks(3, 3)), (std::vector<double>{3}));
  EXPECT_EQ(NiceTicks(NAN, 1).values.size(), 1u);
}

TEST(NiceTicksTest, LabelsHaveTheStepsDecimalsAndNoNegativeZero) {
  EXPECT_EQ(TickLabel(-0.0, 1), "0.0");
  EXPECT_EQ(TickLabel(-1e-17, 2), "0.00");
  EXPECT_EQ(TickLabel(-20, 0), "\u221220");  // a minus sign, not a hyphen
  EXPECT_EQ(TickLabel(0.015, 3), "0.015");
  EXPECT_EQ(NiceTicks(0, 1).decimals, 1);
}

TEST(PaddedRangeTest, WidensBySpanFractionOrAroundASingleValue) {
  const AxisRange r = PaddedRange(-100, -20, 0.05);
  EXPECT_DOUBLE_EQ(r.low, -104);
  EXPECT_DOUBLE_EQ(r.high, -16);
  const AxisRange single = PaddedRange(-40, -40, 0.05);
  EXPECT_DOUBLE_EQ(single.low, -44);
  EXPECT_DOUBLE_EQ(single.high, -36);
  const AxisRange none = PaddedRange(INFINITY, -INFINITY, 0.05);
  EXPECT_EQ(none.low, 0);
  EXPECT_EQ(none.high, 1);
}

IterationRecord Record(int rollouts, double reward, double mean_policy_reward) {
  IterationRecord r;
  r.rollouts = rollouts;
  r.eval_reward = reward;
  r.eval_mean_policy_reward = mean_policy_reward;
  return r;
}

TEST(SeriesFromRunsTest, MeanAndSampleStdOverTheRunsThatReachedEachPoint) {
  const std::vector<std::vector<IterationRecord>> runs = {
      {Record(0, -100, -90), Record(30, -80, -70), Record(40, -60, -50)},
      {Record(0, -98, -92), Record(30, -70, -60)},
      {Record(0, -96, -94), Record(30, -75, -65), Record(40, -50, -40)}};
  const CurveSeries series = SeriesFromRuns("vae5 (3 runs)", runs);
  EXPECT_EQ(series.label, "vae5 (3 runs)");
  EXPECT_EQ(series.x, (std::vector<double>{0, 30, 40}));
  // x = 0: -100, -98, -96 -> mean -98, sample variance (4 + 0 + 4) / 2 = 4.
  EXPECT_DOUBLE_EQ(series.mean[0], -98);
  EXPECT_DOUBLE_EQ(series.std[0], 2);
  // x = 30: -80, -70, -75 -> mean -75, variance (25 + 25 + 0) / 2 = 25.
  EXPECT_DOUBLE_EQ(series.mean[1], -75);
  EXPECT_DOUBLE_EQ(series.std[1], 5);
  // x = 40: only runs 1 and 3: -60, -50 -> mean -55, variance (25 + 25) / 1 = 50.
  EXPECT_DOUBLE_EQ(series.mean[2], -55);
  EXPECT_DOUBLE_EQ(series.std[2], std::sqrt(50.0));

  const CurveSeries mean_policy = MeanPolicySeriesFromRuns("mean", runs);
  EXPECT_DOUBLE_EQ(mean_policy.mean[0], -92);
  EXPECT_DOUBLE_EQ(mean_policy.std[0], 2);
  EXPECT_DOUBLE_EQ(mean_policy.mean[2], -45);
}

TEST(SeriesFromRunsTest, OneRunHasZeroStdAndNoRunsNoPoints) {
  const CurveSeries one = SeriesFromRuns("one", {{Record(0, -3, 0), Record(10, -2, 0)}});
  EXPECT_EQ(one.mean, (std::vector<double>{-3, -2}));
  EXPECT_EQ(one.std, (std::vector<double>{0, 0}));
  EXPECT_TRUE(SeriesFromRuns("none", {}).x.empty());
}

LineChart TwoSeriesChart() {
  LineChart chart;
  chart.title = "Pendulum & <camera>";
  chart.series.push_back({"vae5_dyn (5 runs)", {0, 30, 40}, {-98, -75, -55}, {2, 5, 7}});
  chart.series.push_back({"pca \"20\" (5 runs)", {0, 30, 40}, {-97, -85, -70}, {1, 3, NAN}});
  return chart;
}

TEST(LineChartTest, SvgIsWellFormedWithEscapedText) {
  SvgCanvas canvas(kLineChartWidth, kLineChartHeight);
  DrawLineChart(TwoSeriesChart(), kLineChartWidth, kLineChartHeight, canvas);
  const std::string svg = canvas.Finish();
  EXPECT_EQ(testing::XmlProblem(svg), "");
  EXPECT_NE(svg.find("Pendulum &amp; &lt;camera&gt;"), std::string::npos);
  EXPECT_NE(svg.find("pca &quot;20&quot; (5 runs)"), std::string::npos);
  EXPECT_NE(svg.find(">roll-outs</text>"), std::string::npos);
  EXPECT_NE(svg.find(">\u221280</text>"), std::string::npos);  // a y tick label
  // Both series' colours (Okabe-Ito blue and vermillion) are drawn.
  EXPECT_NE(svg.find("stroke=\"#0072b2\""), std::string::npos);
  EXPECT_NE(svg.find("stroke=\"#d55e00\""), std::string::npos);
}

size_t Count(const std::string& text, const std::string& part) {
  size_t count = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) {
    ++count;
  }
  return count;
}

TEST(LineChartTest, StyleChoosesColourDashesAndErrorBars) {
  LineChart chart;
  chart.series.push_back({"stochastic", {0, 100}, {-90, -40}, {5, 5}});
  chart.series.push_back({"mean policy", {0, 100}, {-80, -30}, {5, 5}, {0, true, false}});
  SvgCanvas canvas(kLineChartWidth, kLineChartHeight);
  DrawLineChart(chart, kLineChartWidth, kLineChartHeight, canvas);
  const std::string svg = canvas.Finish();
  // Both series in the first palette colour, none in the second.
  EXPECT_EQ(Count(svg, "#d55e00"), 0u);
  // The solid series: one polyline in the plot and a legend swatch; the dashed one: many.
  const size_t polylines = Count(svg, "<polyline");
  EXPECT_GT(polylines, 20u);
  // Error bars (a bar and two caps per point, 1 unit wide) only for the first series.
  EXPECT_EQ(Count(svg, "stroke=\"#0072b2\" stroke-width=\"1\""), 2u * 3u);
  // Open markers: white centres on the dashed series' two points and its legend entry.
  EXPECT_EQ(Count(svg, "r=\"1.3\" fill=\"#ffffff\""), 3u);
}

TEST(LineChartTest, EmptyChartStillDrawsAxes) {
  SvgCanvas canvas(kLineChartWidth, kLineChartHeight);
  DrawLineChart(LineChart{}, kLineChartWidth, kLineChartHeight, canvas);
  const std::string svg = canvas.Finish();
  EXPECT_EQ(testing::XmlProblem(svg), "");
  EXPECT_NE(svg.find(">average reward per step</text>"), std::string::npos);
}

TEST(LineChartTest, MismatchedSeriesLengthsAreRejected) {
  LineChart chart;
  chart.series.push_back({"bad", {0, 1}, {1}, {0, 0}});
  SvgCanvas canvas(10, 10);
  EXPECT_THROW(DrawLineChart(chart, 10, 10, canvas), std::invalid_argument);
}

}  // namespace
}  // namespace srl::runtime
