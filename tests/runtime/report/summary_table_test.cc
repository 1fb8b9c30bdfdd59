#include "runtime/report/summary_table.h"

#include <gtest/gtest.h>

namespace srl::runtime {
namespace {

std::vector<SummaryRow> Rows() {
  SummaryRow good;
  good.group = "fig4/vae5_dyn";
  good.runs = 3;
  good.final_mean = -12.345;
  good.final_std = 1.5;
  good.auc_mean = -20.25;
  good.auc_std = 2.125;
  SummaryRow failed;
  failed.group = "fig4/pca 100%";
  failed.runs = 3;
  failed.failed = 1;
  failed.final_mean = -30;  // statistics of the other runs: not shown
  return {good, failed};
}

TEST(SummaryTableTest, MetricNames) {
  EXPECT_EQ(ParseSummaryMetric("both"), SummaryMetric::kBoth);
  EXPECT_EQ(ParseSummaryMetric("final"), SummaryMetric::kFinal);
  EXPECT_EQ(ParseSummaryMetric("auc"), SummaryMetric::kAuc);
  EXPECT_FALSE(ParseSummaryMetric("Final").has_value());
}

TEST(SummaryTableTest, MarkdownGolden) {
  const std::string both =
      "| variant | runs | final reward per step | area under curve |\n"
      "| --- | ---: | ---: | ---: |\n"
      "| fig4/vae5_dyn | 3 | -12.35 ± 1.50 | -20.25 ± 2.12 |\n"
      "| fig4/pca 100% | 3 | n/a (1 of 3 runs failed) | n/a (1 of 3 runs failed) |\n";
  EXPECT_EQ(SummaryMarkdown(Rows()), both);
  EXPECT_EQ(SummaryMarkdown(Rows(), SummaryMetric::kBoth), both);
  EXPECT_EQ(SummaryMarkdown(Rows(), SummaryMetric::kAuc),
            "| variant | runs | area under curve |\n"
            "| --- | ---: | ---: |\n"
            "| fig4/vae5_dyn | 3 | -20.25 ± 2.12 |\n"
            "| fig4/pca 100% | 3 | n/a (1 of 3 runs failed) |\n");
}

TEST(SummaryTableTest, CsvGolden) {
  EXPECT_EQ(SummaryCsv(Rows()),
            "variant,runs,failed,missing,final_mean,final_std,auc_mean,auc_std\n"
            "fig4/vae5_dyn,3,0,0,-12.345,1.5,-20.25,2.125\n"
            "fig4/pca 100%,3,1,0,,,,\n");
  EXPECT_EQ(SummaryCsv(Rows(), SummaryMetric::kFinal),
            "variant,runs,failed,missing,final_mean,final_std\n"
            "fig4/vae5_dyn,3,0,0,-12.345,1.5\n"
            "fig4/pca 100%,3,1,0,,\n");
  std::vector<SummaryRow> quoted = {Rows()[0]};
  quoted[0].group = "a,\"b\"";
  EXPECT_EQ(SummaryCsv(quoted, SummaryMetric::kAuc),
            "variant,runs,failed,missing,auc_mean,auc_std\n"
            "\"a,\"\"b\"\"\",3,0,0,-20.25,2.125\n");
}

TEST(SummaryTableTest, RunsNotYetDoneAreCountedApartFromFailures) {
  IterationRecord first, last;
  first.rollouts = 0;
  first.eval_reward = -90.0;
  last.rollouts = 10;
  last.eval_reward = -30.0;
  std::vector<RunResult> runs = {{"e/a", {first, last}, false, false},
                                 {"e/a", {}, false, true},
                                 {"e/b", {}, false, true}};
  const std::vector<SummaryRow> rows = Summarize(runs);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].missing, 1);
  EXPECT_EQ(rows[0].failed, 0);
  EXPECT_EQ(rows[0].completed(), 1);
  EXPECT_EQ(SummaryMarkdown(rows, SummaryMetric::kFinal),
            "| variant | runs | final reward per step |\n"
            "| --- | ---: | ---: |\n"
            "| e/a | 2 | -30.00 ± 0.00 (1 of 2 runs) |\n"
            "| e/b | 1 | n/a (not run yet) |\n");
  EXPECT_EQ(SummaryCsv(rows, SummaryMetric::kFinal),
            "variant,runs,failed,missing,final_mean,final_std\n"
            "e/a,2,0,1,-30,0\n"
            "e/b,1,0,1,,\n");
}

TEST(SummaryTableTest, LatexGolden) {
  EXPECT_EQ(SummaryLatex(Rows(), "Pendulum_vae: 5% noise"),
            "\\begin{table}[ht]\n"
            "\\centering\n"
            "\\caption{Pendulum\\_vae: 5\\% noise}\n"
            "\\begin{tabular}{lrrr}\n"
            "\\toprule\n"
            "variant & runs & final reward per step & area under curve \\\\\n"
            "\\midrule\n"
            "fig4/vae5\\_dyn & 3 & $-12.35 \\pm 1.50$ & $-20.25 \\pm 2.12$ \\\\\n"
            "fig4/pca 100\\% & 3 & n/a (1 of 3 runs failed) & n/a (1 of 3 runs failed) \\\\\n"
            "\\bottomrule\n"
            "\\end{tabular}\n"
            "\\end{table}\n");
  EXPECT_EQ(SummaryLatex({Rows()[0]}, "", SummaryMetric::kFinal),
            "\\begin{table}[ht]\n"
            "\\centering\n"
            "\\begin{tabular}{lrr}\n"
            "\\toprule\n"
            "variant & runs & final reward per step \\\\\n"
            "\\midrule\n"
            "fig4/vae5\\_dyn & 3 & $-12.35 \\pm 1.50$ \\\\\n"
            "\\bottomrule\n"
            "\\end{tabular}\n"
            "\\end{table}\n");
}

TEST(SummaryTableTest, LatexEscapesSpecialCharacters) {
  std::vector<SummaryRow> rows = {Rows()[0]};
  rows[0].group = "a&b#c$d{e}f~g^h\\i";
  const std::string latex = SummaryLatex(rows, "");
  EXPECT_NE(latex.find("a\\&b\\#c\\$d\\{e\\}f\\textasciitilde{}g\\textasciicircum{}h"
                       "\\textbackslash{}i & 3"),
            std::string::npos);
}

}  // namespace
}  // namespace srl::runtime
