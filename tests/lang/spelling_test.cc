#include "lang/spelling.h"

#include <gtest/gtest.h>

namespace srl::lang {
namespace {

TEST(SpellingTest, EditDistanceCountsEdits) {
  EXPECT_EQ(EditDistance("", ""), 0);
  EXPECT_EQ(EditDistance("abc", ""), 3);
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("camra", "camera"), 1);
  EXPECT_EQ(EditDistance("camera", "camera"), 0);
}

TEST(SpellingTest, SwappedLettersAreOneEdit) {
  EXPECT_EQ(EditDistance("lenght", "length"), 1);
  EXPECT_EQ(EditDistance("ab", "ba"), 1);
}

TEST(SpellingTest, ClosestMatchSuggestsPlausibleTypos) {
  const std::vector<std::string> keys = {"length", "mass", "friction", "max_torque"};
  EXPECT_EQ(ClosestMatch("lenght", keys), "length");
  EXPECT_EQ(ClosestMatch("mas", keys), "mass");
  EXPECT_EQ(ClosestMatch("max_torq", keys), "max_torque");
  EXPECT_EQ(ClosestMatch("velocity", keys), std::nullopt);
}

TEST(SpellingTest, ShortWordsAllowOneEdit) {
  const std::vector<std::string> units = {"m", "kg", "s", "ms"};
  EXPECT_EQ(ClosestMatch("kgs", units), "kg");
  EXPECT_EQ(ClosestMatch("xyz", units), std::nullopt);
}

TEST(SpellingTest, ExactMatchIsNotSuggestedAndTiesGoFirst) {
  EXPECT_EQ(ClosestMatch("mass", {"mass"}), std::nullopt);
  EXPECT_EQ(ClosestMatch("cat", {"bat", "car"}), "bat");
}

}  // namespace
}  // namespace srl::lang
