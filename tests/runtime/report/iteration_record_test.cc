#include "runtime/report/iteration_record.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "runtime/report/csv_cells.h"

namespace srl::runtime {
namespace {

TEST(IterationRecordTest, FormatDoubleRoundTripsExactly) {
  for (double v : {0.1, -97.123456789012345, 1e-300, 5e-324, 1.0 / 3.0, 123456789.0, -0.0}) {
    const std::string text = FormatDouble(v);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
  }
  EXPECT_EQ(FormatDouble(2.5), "2.5");
  EXPECT_EQ(FormatDouble(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatDouble(-INFINITY), "-inf");
}

TEST(IterationRecordTest, CurveCsvRoundTripsEveryField) {
  IterationRecord a;
  a.iteration = 3;
  a.rollouts = 50;
  a.samples = 1512;
  a.eval_reward = -33.25;
  a.eval_reward_std = 4.0 / 3.0;
  a.eval_mean_policy_reward = -30.5;
  a.eval_mean_steps = 49.7;
  a.kl = 0.4999;
  a.eta = 12.5;
  a.ess = 800.25;
  a.feature_violation = 1e-7;
  a.dual_value = -20.0;
  a.solver_status = "Solve_Succeeded";
  a.solver_iterations = 17;
  a.lambda = 0.01;
  a.policy_noise_std = 0.03;
  a.policy_prior_std = 41.5;
  a.policy_std_mean = 2.5;
  a.policy_std_min = 0.25;
  a.policy_std_max = 7.0;
  a.at_limit = 0.125;
  a.policy_kl = 0.375;
  a.state_lengths = "0.5 0.75 2.25";
  a.embedding_lengths = "0.25 0.5 1 12";
  a.gp_mean_gap = 0.0625;
  a.gp_std_ratio = 1.03125;
  a.bellman_rank = 412;
  a.bellman_effective_rank = 37.5;
  a.encoder_loss = 3.5;
  a.encoder_reconstruction = 0.125;
  IterationRecord b;
  const std::string csv = CurveCsv({a, b});
  std::string error;
  const auto parsed = ParseCurveCsv(csv, &error);
  ASSERT_TRUE(parsed) << error;
  ASSERT_EQ(parsed->size(), 2u);
  EXPECT_EQ(CurveCsv(*parsed), csv);
  EXPECT_EQ((*parsed)[0].solver_status, "Solve_Succeeded");
  EXPECT_EQ((*parsed)[0].eval_reward_std, 4.0 / 3.0);
  EXPECT_EQ((*parsed)[0].state_lengths, "0.5 0.75 2.25");
  EXPECT_EQ((*parsed)[0].embedding_lengths, "0.25 0.5 1 12");
  EXPECT_EQ((*parsed)[0].gp_mean_gap, 0.0625);
  EXPECT_EQ((*parsed)[0].gp_std_ratio, 1.03125);
  EXPECT_EQ((*parsed)[0].bellman_rank, 412);
  EXPECT_EQ((*parsed)[0].policy_kl, 0.375);
}

// A record written before a column existed reads, the column at its default; a header with an
// unknown or repeated name does not.
TEST(IterationRecordTest, ParseReadsTheColumnsItsHeaderNames) {
  IterationRecord a;
  a.iteration = 3;
  a.eta = 2.5;
  a.gp_std_ratio = 1.25;
  const std::string csv = CurveCsv({a});
  const size_t header_end = csv.find('\n');
  std::vector<std::string> names = *SplitCsvCells(csv.substr(0, header_end));
  std::vector<std::string> cells =
      *SplitCsvCells(csv.substr(header_end + 1, csv.size() - header_end - 2));
  ASSERT_EQ(names.size(), cells.size());
  auto without = [&](const std::string& dropped) {
    std::string head, row;
    for (size_t c = 0; c < names.size(); ++c) {
      if (names[c] == dropped) continue;
      head += (head.empty() ? "" : ",") + names[c];
      row += (row.empty() ? "" : ",") + cells[c];
    }
    return head + "\n" + row + "\n";
  };
  std::string error;
  const auto older = ParseCurveCsv(without("gp_std_ratio"), &error);
  ASSERT_TRUE(older) << error;
  EXPECT_EQ((*older)[0].iteration, 3);
  EXPECT_EQ((*older)[0].eta, 2.5);
  EXPECT_EQ((*older)[0].gp_std_ratio, IterationRecord{}.gp_std_ratio);
  EXPECT_FALSE(ParseCurveCsv("iteration,no_such_column\n1,2\n", &error));
  EXPECT_EQ(error, "missing or unexpected header");
  EXPECT_FALSE(ParseCurveCsv("iteration,eta,eta\n1,2,2\n", &error));
  EXPECT_FALSE(ParseCurveCsv("eta,iteration\n1,2\n", &error));
}

TEST(IterationRecordTest, ParseRejectsTruncatedRow) {
  IterationRecord a;
  std::string csv = CurveCsv({a});
  csv.resize(csv.size() - 5);
  std::string error;
  EXPECT_FALSE(ParseCurveCsv(csv, &error));
  EXPECT_EQ(error, "malformed row at line 2");
}

}  // namespace
}  // namespace srl::runtime
