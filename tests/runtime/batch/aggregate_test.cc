// What the report renderer writes into figures: legend labels that count runs correctly, the
// title and legend of a diagnostics figure.
#include "runtime/batch/aggregate.h"

#include <gtest/gtest.h>

#include "tests/runtime/batch/batch_test_util.h"

namespace srl::runtime::batch {
namespace {

using testing::Records;
using testing::ScratchTest;

class CurvesLegendTest : public ScratchTest {
 protected:
  std::string DrawnSvg(const std::vector<GroupCurves>& groups) {
    lang::ComponentSpec figure;
    figure.keyword = "figure";
    figure.name = "c";
    const std::string stem = (scratch_ / "c").string();
    ReportRenderer().Curves(figure, groups, stem);
    return ReadFile(stem + ".svg");
  }
};

TEST_F(CurvesLegendTest, CountsRunsAndFailedRunsInTheSingularAndPlural) {
  GroupCurves one{"noisy", {Records(3, -60), Records(3, -55), Records(3, -58), Records(3, -57)},
                  1, 0, {Records(1, -70)}};
  GroupCurves two{"raw", {Records(3, -50)}, 2, 0, {Records(1, -70), Records(2, -65)}};
  GroupCurves single{"vae", {Records(3, -30)}, 0, 0, {}};
  const std::string svg = DrawnSvg({one, two, single});
  EXPECT_NE(svg.find(">noisy (1 failed run, until it failed)<"), std::string::npos) << svg;
  EXPECT_NE(svg.find(">noisy (4 of 5 runs, 1 failed)<"), std::string::npos);
  EXPECT_NE(svg.find(">raw (2 failed runs, until they failed)<"), std::string::npos);
  EXPECT_NE(svg.find(">raw (1 of 3 runs, 2 failed)<"), std::string::npos);
  EXPECT_NE(svg.find(">vae (1 run)<"), std::string::npos);
}

class DiagnosticsRendererTest : public ScratchTest {};

lang::FieldValue Text(const std::string& text) {
  lang::FieldValue value;
  value.type = lang::ValueType::kString;
  value.value = text;
  return value;
}

TEST_F(DiagnosticsRendererTest, FigureHasTheBlocksTitleAndEachSeedInEveryPanelsLegend) {
  const lang::ComponentSpec figure{"figure", "", "why", {{"title", Text("Seeds 0 and 3")}}, {}};
  const std::string stem = (scratch_ / "why").string();
  ReportRenderer().Diagnostics(figure, {{"seed 0", Records(3, -60)}, {"seed 3", {}}}, stem);
  const std::string svg = ReadFile(stem + ".svg");
  EXPECT_NE(svg.find(">Seeds 0 and 3</text>"), std::string::npos) << svg;
  size_t entries = 0;
  for (size_t at = svg.find(">seed 3</text>"); at != std::string::npos;
       at = svg.find(">seed 3</text>", at + 1)) {
    ++entries;
  }
  EXPECT_EQ(entries, 5u);
  EXPECT_TRUE(std::filesystem::exists(stem + ".png"));
}

}  // namespace
}  // namespace srl::runtime::batch
