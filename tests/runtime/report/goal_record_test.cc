#include "runtime/report/goal_record.h"

#include <gtest/gtest.h>

#include <cmath>

namespace srl::runtime {
namespace {

std::vector<GoalRolloutRecord> Sample() {
  return {{0, 12, "reset", 5.0, 0.1 + 0.2, 0.05, -3.25},
          {1, 3, "step_limit", 5.000000000000001, 4.5, 4.4, -17.0 / 3.0}};
}

TEST(GoalRecordTest, RoundTripsBitExactly) {
  const std::vector<GoalRolloutRecord> records = Sample();
  std::string error;
  const auto parsed = ParseGoalCsv(GoalCsv(records), &error);
  ASSERT_TRUE(parsed) << error;
  ASSERT_EQ(parsed->size(), records.size());
  for (size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ((*parsed)[i].rollout, records[i].rollout);
    EXPECT_EQ((*parsed)[i].steps, records[i].steps);
    EXPECT_EQ((*parsed)[i].end, records[i].end);
    EXPECT_EQ((*parsed)[i].start_deg, records[i].start_deg);
    EXPECT_EQ((*parsed)[i].final_deg, records[i].final_deg);
    EXPECT_EQ((*parsed)[i].min_deg, records[i].min_deg);
    EXPECT_EQ((*parsed)[i].reward_per_step, records[i].reward_per_step);
  }
}

TEST(GoalRecordTest, HeaderIsFixedAndReadableByPandas) {
  const std::string text = GoalCsv(Sample());
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "rollout,steps,end,start_deg,final_deg,min_deg,reward_per_step");
  EXPECT_EQ(GoalCsv({}), "rollout,steps,end,start_deg,final_deg,min_deg,reward_per_step\n");
}

TEST(GoalRecordTest, MalformedFilesAreErrorsWithTheLine) {
  std::string error;
  EXPECT_FALSE(ParseGoalCsv("", &error));
  EXPECT_EQ(error.rfind("line 1: expected the header", 0), 0u) << error;
  const std::string header = "rollout,steps,end,start_deg,final_deg,min_deg,reward_per_step\n";
  EXPECT_FALSE(ParseGoalCsv(header + "0,12,reset,5,0.3,0.05\n", &error));
  EXPECT_EQ(error, "line 2: 6 cells, expected 7");
  EXPECT_FALSE(ParseGoalCsv(header + "0,12,reset,5,0.3,0.05,-3\n1,2.5,reset,5,1,1,-3\n", &error));
  EXPECT_EQ(error.rfind("line 3: malformed cell", 0), 0u) << error;
  EXPECT_FALSE(ParseGoalCsv(header + "0,12,reset,five,0.3,0.05,-3\n", &error));
  EXPECT_FALSE(ParseGoalCsv(header + "0,12,,5,0.3,0.05,-3\n", &error));
}

TEST(GoalRecordTest, RejectsAnEndReasonThatWouldBreakTheFile) {
  std::vector<GoalRolloutRecord> records = Sample();
  records[0].end = "a,b";
  EXPECT_THROW(GoalCsv(records), std::invalid_argument);
}

}  // namespace
}  // namespace srl::runtime
