#include "runtime/report/claims_table.h"

#include <gtest/gtest.h>

#include <cmath>

#include "runtime/report/summary_table.h"

namespace srl::runtime {
namespace {

// A curve evaluated after 0, 30, 40 and 50 roll-outs.
std::vector<IterationRecord> Curve(double a, double b, double c, double d) {
  std::vector<IterationRecord> records(4);
  const int rollouts[] = {0, 30, 40, 50};
  const double rewards[] = {a, b, c, d};
  for (int i = 0; i < 4; ++i) {
    records[i].iteration = i;
    records[i].rollouts = rollouts[i];
    records[i].eval_reward = rewards[i];
  }
  return records;
}

ClaimRun MakeRun(int seed_index, bool completed, std::vector<IterationRecord> records) {
  return {seed_index, 1000u + static_cast<uint64_t>(seed_index), completed, std::move(records)};
}

TEST(ClaimsTableTest, MetricsReadTheCurveAsTablesAndFiguresDo) {
  const std::vector<IterationRecord> curve = Curve(-90, -60, -40, -30);
  EXPECT_EQ(ClaimMetricValue(curve, *ParseClaimMetric("final", 0)), FinalReward(curve));
  EXPECT_EQ(ClaimMetricValue(curve, *ParseClaimMetric("final", 0)), -30);
  EXPECT_EQ(ClaimMetricValue(curve, *ParseClaimMetric("area", 0)), AreaUnderCurve(curve));
  // After N: the last evaluation at or before N roll-outs, if the curve reaches N.
  EXPECT_EQ(ClaimMetricValue(curve, *ParseClaimMetric("after", 40)), -40);
  EXPECT_EQ(ClaimMetricValue(curve, *ParseClaimMetric("after", 45)), -40);
  EXPECT_EQ(ClaimMetricValue(curve, *ParseClaimMetric("after", 0)), -90);
  EXPECT_EQ(ClaimMetricValue(curve, *ParseClaimMetric("after", 50)), -30);
  EXPECT_FALSE(ClaimMetricValue(curve, *ParseClaimMetric("after", 51)));
  EXPECT_FALSE(ClaimMetricValue({}, *ParseClaimMetric("final", 0)));
  EXPECT_FALSE(ParseClaimMetric("auc", 0));
  EXPECT_EQ(ClaimMetricText(*ParseClaimMetric("after", 100)), "after 100 rollouts");
  EXPECT_EQ(ClaimMetricText(*ParseClaimMetric("area", 0)), "area");
}

TEST(ClaimsTableTest, VerdictFollowsTheFixedRule) {
  auto verdict = [](int n, double mean, double p) {
    PairedTest test;
    test.n = n;
    test.mean = mean;
    test.t_p = p;
    return ClaimVerdict(test);
  };
  EXPECT_EQ(verdict(2, 5.0, 0.001), kTooFewSeeds);
  EXPECT_EQ(verdict(0, 0.0, NAN), kTooFewSeeds);
  EXPECT_EQ(verdict(3, 0.0, 1.0), kNoDifference);
  EXPECT_EQ(verdict(5, 2.0, 0.049), kReproduced);
  EXPECT_EQ(verdict(5, 2.0, 0.05), kSameDirection);
  EXPECT_EQ(verdict(5, -2.0, 0.01), kContradicted);
  EXPECT_EQ(verdict(5, -2.0, 0.5), kOppositeDirection);
}

TEST(ClaimsTableTest, RunsArePairedBySeedWhenCompletedInBoth) {
  // Both run seeds 0-3 and 5, only `better` seed 4; seed 2 of `better` failed and seed 3 of
  // `other` is not done: seeds 0, 1 and 5 are paired.
  const std::vector<ClaimRun> better = {MakeRun(0, true, Curve(-90, -50, -30, -20)),
                                        MakeRun(1, true, Curve(-90, -50, -30, -25)),
                                        MakeRun(2, false, {}),
                                        MakeRun(3, true, Curve(-90, -50, -30, -21)),
                                        MakeRun(4, true, Curve(-90, -50, -30, -21)),
                                        MakeRun(5, true, Curve(-90, -50, -30, -22))};
  const std::vector<ClaimRun> other = {
      MakeRun(5, true, Curve(-90, -50, -30, -32)), MakeRun(0, true, Curve(-90, -50, -30, -30)),
      MakeRun(1, true, Curve(-90, -50, -30, -36)), MakeRun(2, true, Curve(-90, -50, -30, -30)),
      MakeRun(3, false, {})};
  const ClaimComparison c = CompareClaimRuns(*ParseClaimMetric("final", 0), better, other);
  EXPECT_EQ(c.planned, 5);
  EXPECT_EQ(c.seeds, (std::vector<int>{0, 1, 5}));
  // Differences 10, 11, 10: mean 31/3.
  EXPECT_EQ(c.test.n, 3);
  EXPECT_DOUBLE_EQ(c.test.mean, 31.0 / 3);
  EXPECT_DOUBLE_EQ(c.test.t_p, PairedTTestP({10, 11, 10}));
  EXPECT_DOUBLE_EQ(c.test.wilcoxon_p, 0.25);  // 3 positive ranks: 2 / 8
  EXPECT_EQ(c.verdict, kReproduced);
  // After 40 roll-outs the curves agree: no difference.
  EXPECT_EQ(CompareClaimRuns(*ParseClaimMetric("after", 40), better, other).verdict, kNoDifference);
}

std::vector<ClaimRow> Rows() {
  ClaimRow row;
  row.experiment = "fig4";
  row.claim = "vae_beats_raw";
  row.title = "VAE | raw";
  row.paper = "III-B: VAE features yield higher rewards, than raw";
  row.better = "vae5";
  row.other = "raw";
  row.metric = "final";
  row.comparison.planned = 5;
  row.comparison.seeds = {0, 1, 2, 3};
  row.comparison.test = {4, 2.5, 1.25, 0.0123456, 0.125};
  row.comparison.verdict = kReproduced;
  ClaimRow few = row;
  few.other = "pca5";
  few.metric = "after 100 rollouts";
  few.comparison.planned = 5;
  few.comparison.seeds = {3};
  few.comparison.test = {1, -0.5, 0.0, NAN, 1.0};
  few.comparison.verdict = kTooFewSeeds;
  return {row, few};
}

TEST(ClaimsTableTest, MarkdownSectionsGolden) {
  EXPECT_EQ(ClaimsMarkdownSections(Rows()),
            "## vae_beats_raw: VAE | raw\n"
            "\n"
            "Paper: III-B: VAE features yield higher rewards, than raw\n"
            "\n"
            "| better | other | metric | n | seeds | mean difference | std | t-test p | "
            "Wilcoxon p | verdict |\n"
            "| --- | --- | --- | ---: | --- | ---: | ---: | ---: | ---: | --- |\n"
            "| vae5 | raw | final | 4 of 5 | 0, 1, 2, 3 | +2.50 | 1.25 | 0.0123 | 0.1250 | "
            "reproduced |\n"
            "| vae5 | pca5 | after 100 rollouts | 1 of 5 | 3 | -0.50 | n/a | n/a | 1.0000 | "
            "too few seeds |\n");
}

TEST(ClaimsTableTest, MarkdownOverviewCountsTheVerdicts) {
  const std::string text = ClaimsMarkdownOverview(Rows());
  EXPECT_NE(
      text.find("| fig4 | vae_beats_raw | vae5 | raw | final | 4 of 5 | 0, 1, 2, 3 | +2.50 |"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("| reproduced | 1 |\n"), std::string::npos);
  EXPECT_NE(text.find("| too few seeds | 1 |\n"), std::string::npos);
  EXPECT_NE(text.find("| contradicted | 0 |\n"), std::string::npos);
  // The paper's statement once per claim.
  EXPECT_NE(text.find("- `fig4/vae_beats_raw`: III-B: VAE features"), std::string::npos);
  EXPECT_EQ(text.find("III-B", text.find("III-B") + 1), std::string::npos);
}

TEST(ClaimsTableTest, CsvGolden) {
  EXPECT_EQ(ClaimsCsv(Rows()),
            "experiment,claim,title,paper,better,other,metric,n,planned,seeds,mean_difference,"
            "std,t_p,wilcoxon_p,verdict\n"
            "fig4,vae_beats_raw,VAE | raw,\"III-B: VAE features yield higher rewards, than raw\","
            "vae5,raw,final,4,5,0 1 2 3,2.500000,1.250000,0.0123456,0.125,reproduced\n"
            "fig4,vae_beats_raw,VAE | raw,\"III-B: VAE features yield higher rewards, than raw\","
            "vae5,pca5,after 100 rollouts,1,5,3,-0.500000,,,1,too few seeds\n");
}

TEST(ClaimsTableTest, SmallPValuesAreNotWrittenAsZero) {
  std::vector<ClaimRow> rows = {Rows()[0]};
  rows[0].comparison.test.t_p = 3.2e-7;
  EXPECT_NE(ClaimsMarkdownSections(rows).find("| 3.2e-07 |"), std::string::npos);
  EXPECT_NE(ClaimsCsv(rows).find(",3.2e-07,"), std::string::npos);
}

}  // namespace
}  // namespace srl::runtime
