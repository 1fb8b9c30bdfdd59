#include "runtime/report/diagnostics_figure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>

#include "runtime/core/atomic_file.h"
#include "tests/runtime/report/xml_check.h"

namespace srl::runtime {
namespace {

namespace fs = std::filesystem;

// A run of `updates` policy updates; iteration 0 is the initial policy (no diagnostics).
std::vector<IterationRecord> Run(int updates, double offset) {
  std::vector<IterationRecord> records;
  for (int i = 0; i <= updates; ++i) {
    IterationRecord r;
    r.iteration = i;
    r.rollouts = 30 + 10 * i;
    r.eval_reward = offset - 90 + 10 * i;
    r.eval_mean_policy_reward = offset - 80 + 10 * i;
    if (i > 0) {
      r.eta = std::pow(10.0, i);
      r.policy_noise_std = 9 - i;
      r.policy_std_mean = 7 - 0.5 * i;
      r.at_limit = 0.2 * i;
      r.policy_kl = 0.1 * i + offset / 100;
    }
    records.push_back(r);
  }
  return records;
}

DiagnosticsFigure TwoRuns() {
  return {"Why seed 3 stalls",
          {{"seed 0", Run(4, 0)}, {"seed 3 (failed after 3 updates)", Run(3, 5)}}};
}

struct Polyline {
  std::string colour;
  std::vector<Point> points;
  double Length() const {
    double length = 0;
    for (size_t i = 1; i < points.size(); ++i)
      length += std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
    return length;
  }
};

std::vector<Polyline> Polylines(const std::string& svg) {
  std::vector<Polyline> lines;
  const std::regex element("<polyline points=\"([^\"]*)\" fill=\"none\" stroke=\"(#[0-9a-f]+)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), element);
       it != std::sregex_iterator(); ++it) {
    Polyline line{(*it)[2], {}};
    std::istringstream pairs((*it)[1].str());
    std::string pair;
    while (pairs >> pair) {
      const size_t comma = pair.find(',');
      line.points.push_back({std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1))});
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

size_t Count(const std::string& text, const std::string& part) {
  size_t count = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++count;
  return count;
}

// The y attribute of the one text element that reads `text`; NaN when there is none.
double TextY(const std::string& svg, const std::string& text) {
  const size_t end = svg.find(">" + text + "</text>");
  if (end == std::string::npos) return std::nan("");
  const size_t start = svg.rfind("<text ", end);
  const size_t y = svg.find(" y=\"", start);
  return std::stod(svg.substr(y + 4));
}

class DiagnosticsFigureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() /
              ("srl_diagnostics_" +
               std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string Stem() const { return (folder_ / "why").string(); }

  fs::path folder_;
};

const char kSeed0[] = "#0072b2";  // Okabe-Ito blue and vermillion: the runs' colours
const char kSeed3[] = "#d55e00";

TEST_F(DiagnosticsFigureTest, FivePanelsWithOneLinePerSeedAndColumn) {
  WriteDiagnosticsFigure(TwoRuns(), Stem());
  const std::string svg = ReadFile(Stem() + ".svg");
  EXPECT_EQ(testing::XmlProblem(svg), "");
  // The panels' y labels, top to bottom; the title above them, the x label once at the end.
  const std::vector<std::string> labels = {"eval_reward (per step)", "log10 eta",
                                           "policy_noise_std (action units)", "at_limit (fraction)",
                                           "log10 policy_kl"};
  double previous = -1;
  for (const std::string& label : labels) {
    SCOPED_TRACE(label);
    EXPECT_EQ(Count(svg, ">" + label + "</text>"), 1u);
    EXPECT_GT(TextY(svg, label), previous);
    previous = TextY(svg, label);
  }
  EXPECT_EQ(Count(svg, ">Why seed 3 stalls</text>"), 1u);
  EXPECT_LT(TextY(svg, "Why seed 3 stalls"), TextY(svg, labels[0]));
  EXPECT_EQ(Count(svg, ">roll-outs</text>"), 1u);
  EXPECT_GT(TextY(svg, "roll-outs"), previous);
  // Every panel's legend names both seeds; the dashed columns are named where they are drawn.
  EXPECT_EQ(Count(svg, ">seed 0</text>"), 5u);
  EXPECT_EQ(Count(svg, ">seed 3 (failed after 3 updates)</text>"), 5u);
  EXPECT_EQ(Count(svg, ">seed 0, mean policy</text>"), 1u);
  EXPECT_EQ(Count(svg, ">seed 0, policy_std_mean</text>"), 1u);
  EXPECT_EQ(Count(svg, ">seed 3 (failed after 3 updates), policy_std_mean</text>"), 1u);

  // Solid lines (longer than one dash): one per seed and panel. The first panel has every
  // iteration; the others leave out iteration 0.
  std::map<std::string, std::vector<size_t>> solid;
  std::map<std::string, int> dashes;
  for (const Polyline& line : Polylines(svg)) {
    if (line.Length() > 20) {
      solid[line.colour].push_back(line.points.size());
    } else {
      ++dashes[line.colour];
    }
  }
  EXPECT_EQ(solid[kSeed0], (std::vector<size_t>{5, 4, 4, 4, 4}));
  EXPECT_EQ(solid[kSeed3], (std::vector<size_t>{4, 3, 3, 3, 3}));
  EXPECT_EQ(solid.size(), 2u);
  EXPECT_GT(dashes[kSeed0], 10);  // the mean policy and policy_std_mean, dashed
  EXPECT_GT(dashes[kSeed3], 10);
}

TEST_F(DiagnosticsFigureTest, PanelsShareTheRollOutAxis) {
  const DiagnosticsFigure figure = TwoRuns();
  const std::vector<DiagnosticsPanel> panels = DiagnosticsPanels(figure);
  ASSERT_EQ(panels.size(), 5u);
  WriteDiagnosticsFigure(figure, Stem());
  const std::string svg = ReadFile(Stem() + ".svg");
  // One plot frame per panel, all at the same x and width.
  const std::regex frame(
      "<rect x=\"([0-9.]+)\" y=\"([0-9.]+)\" width=\"([0-9.]+)\" height=\"[0-9.]+\" "
      "fill=\"none\" stroke=\"#222222\"");
  std::vector<std::pair<std::string, std::string>> frames;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), frame); it != std::sregex_iterator();
       ++it) {
    frames.push_back({(*it)[1], (*it)[3]});
  }
  ASSERT_EQ(frames.size(), 5u);
  for (const auto& f : frames) EXPECT_EQ(f, frames.front());
  // Roll-out 40 (iteration 1) is at one x in the first panel and in the second.
  std::vector<Polyline> seed0;
  for (const Polyline& line : Polylines(svg))
    if (line.colour == kSeed0 && line.Length() > 20) seed0.push_back(line);
  ASSERT_EQ(seed0.size(), 5u);
  EXPECT_DOUBLE_EQ(seed0[0].points[1].x, seed0[1].points[0].x);
  EXPECT_DOUBLE_EQ(seed0[0].points.back().x, seed0[4].points.back().x);
  // The PNG is the same drawing at two pixels per unit.
  double height = 0;
  for (const DiagnosticsPanel& panel : panels) height += panel.height;
  std::vector<unsigned char> bytes;
  const std::string png = ReadFile(Stem() + ".png");
  bytes.assign(png.begin(), png.end());
  const cv::Mat image = cv::imdecode(bytes, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, static_cast<int>(kLineChartWidth * kChartPngScale));
  EXPECT_EQ(image.rows, static_cast<int>(std::lround(height * kChartPngScale)));
}

TEST_F(DiagnosticsFigureTest, PanelsLeaveOutWhatTheyCannotShow) {
  DiagnosticsFigure figure = TwoRuns();
  figure.runs[0].records[2].eta = 0;  // no logarithm
  figure.runs[0].records[3].policy_kl = std::nan("");
  figure.runs.push_back({"seed 4 (not run yet)", {}});
  const std::vector<DiagnosticsPanel> panels = DiagnosticsPanels(figure);
  ASSERT_EQ(panels.size(), 5u);
  // Reward: stochastic and mean policy of seeds 0 and 3, and seed 4's legend entry.
  ASSERT_EQ(panels[0].chart.series.size(), 5u);
  EXPECT_EQ(panels[0].chart.series[0].x.size(), 5u);
  EXPECT_TRUE(panels[0].chart.series[1].style.dashed);
  EXPECT_EQ(panels[0].chart.series[4].label, "seed 4 (not run yet)");
  EXPECT_TRUE(panels[0].chart.series[4].x.empty());
  EXPECT_EQ(panels[0].chart.series[4].style.colour_index, 2);
  // log10 eta of the updates 1, 3 and 4 (update 2 has eta 0).
  const CurveSeries& eta = panels[1].chart.series[0];
  EXPECT_EQ(eta.x, (std::vector<double>{40, 60, 70}));
  EXPECT_EQ(eta.mean, (std::vector<double>{1, 3, 4}));
  EXPECT_EQ(panels[4].chart.series[0].x, (std::vector<double>{40, 50, 70}));
  for (const DiagnosticsPanel& panel : panels) {
    for (const CurveSeries& series : panel.chart.series) EXPECT_FALSE(series.style.error_bars);
    EXPECT_FALSE(panel.layout.dodge);
    EXPECT_DOUBLE_EQ(panel.layout.x_range->low, panels[0].layout.x_range->low);
    EXPECT_DOUBLE_EQ(panel.layout.x_range->high, panels[0].layout.x_range->high);
    EXPECT_EQ(panel.layout.min_margins.left, panels[0].layout.min_margins.left);
    EXPECT_EQ(panel.layout.min_margins.right, panels[0].layout.min_margins.right);
  }
  EXPECT_EQ(panels[3].layout.y_range->low, -0.06);  // at_limit on [0, 1]
  WriteDiagnosticsFigure(figure, Stem());
  const std::string svg = ReadFile(Stem() + ".svg");
  EXPECT_EQ(Count(svg, ">seed 4 (not run yet)</text>"), 5u);
  for (const Polyline& line : Polylines(svg)) EXPECT_NE(line.colour, "#009e73");
}

TEST_F(DiagnosticsFigureTest, SameRunsGiveTheSameBytes) {
  WriteDiagnosticsFigure(TwoRuns(), (folder_ / "a").string());
  WriteDiagnosticsFigure(TwoRuns(), (folder_ / "b").string());
  EXPECT_EQ(ReadFile((folder_ / "a.svg").string()), ReadFile((folder_ / "b.svg").string()));
  EXPECT_EQ(ReadFile((folder_ / "a.png").string()), ReadFile((folder_ / "b.png").string()));
}

}  // namespace
}  // namespace srl::runtime
