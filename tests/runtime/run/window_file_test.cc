#include "runtime/run/window_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace srl::runtime {
namespace {

// Two roll-outs of 2 and 1 transitions, 2 features, 1 action, with values that read back
// exactly only if written bit for bit.
learn::SampleBatch SmallBatch() {
  learn::SampleBatch b;
  b.x.resize(3, 2);
  b.x << 0.1, -std::nextafter(1.0, 2.0), 1e-300, 3.0, -2.5, std::ldexp(1.0, -60);
  b.x_next = -b.x;
  b.actions.resize(3, 1);
  b.actions << 30.0, -30.0, 1.0 / 3.0;
  b.sampled_actions.resize(3, 1);
  b.sampled_actions << 41.25, -30.5, 1.0 / 3.0;
  b.rewards.resize(3);
  b.rewards << -99.0, -std::numbers::pi, 0.0;
  b.rollout_id = {0, 0, 1};
  return b;
}

TEST(WindowFileTest, ReadsBackBitForBit) {
  const learn::SampleBatch b = SmallBatch();
  const std::string text = WindowCsv(b);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "rollout,x1,x2,next_x1,next_x2,action1,sampled_action1,reward");
  std::string error;
  const auto read = ParseWindowCsv(text, &error);
  ASSERT_TRUE(read) << error;
  EXPECT_TRUE(read->x == b.x);
  EXPECT_TRUE(read->x_next == b.x_next);
  EXPECT_TRUE(read->actions == b.actions);
  EXPECT_TRUE(read->sampled_actions == b.sampled_actions);
  EXPECT_TRUE(read->rewards == b.rewards);
  EXPECT_EQ(read->rollout_id, b.rollout_id);
}

TEST(WindowFileTest, WithoutSampledActionsWritesTheClippedOnes) {
  learn::SampleBatch b = SmallBatch();
  b.sampled_actions.resize(0, 0);
  std::string error;
  const auto read = ParseWindowCsv(WindowCsv(b), &error);
  ASSERT_TRUE(read) << error;
  EXPECT_TRUE(read->sampled_actions == b.actions);
}

TEST(WindowFileTest, MalformedFilesAreRefusedWithTheLine) {
  const std::string good = WindowCsv(SmallBatch());
  const std::string header = good.substr(0, good.find('\n') + 1);
  struct Case {
    std::string text, error;
  };
  const Case cases[] = {
      {"", "line 1: not a window header (rollout,x1..,next_x1..,action1..,sampled_action1..,reward)"},
      {"rollout,x1,next_x2,action1,sampled_action1,reward\n",
       "line 1: not a window header (rollout,x1..,next_x1..,action1..,sampled_action1..,reward)"},
      {header, "no transitions"},
      {header + "0,1,2,3,4,5,6\n", "line 2: 7 cells, the header has 8"},
      {header + "0,1,2,3,4,5,6,seven\n", "line 2: 'seven' is not a number"},
      {header + "1,1,2,3,4,5,6,7\n", "line 2: the first roll-out must be 0"},
      {header + "0,1,2,3,4,5,6,7\n2,1,2,3,4,5,6,7\n",
       "line 3: roll-outs must be numbered 0, 1, ... with their rows together"},
      {header + "0.5,1,2,3,4,5,6,7\n",
       "line 2: roll-outs must be numbered 0, 1, ... with their rows together"},
  };
  for (const Case& c : cases) {
    std::string error;
    EXPECT_FALSE(ParseWindowCsv(c.text, &error)) << c.text;
    EXPECT_EQ(error, c.error) << c.text;
  }
}

}  // namespace
}  // namespace srl::runtime
