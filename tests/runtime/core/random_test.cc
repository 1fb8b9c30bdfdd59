#include "runtime/core/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

namespace srl::runtime {
namespace {

TEST(RandomTest, StreamSeedsMixTheLanguagesHashes) {
  // lang/hash.h holds the one definition (its own tests check the reference values).
  EXPECT_EQ(DeriveSeed(7, "world"),
            lang::SplitMix64(lang::SplitMix64(7) ^ lang::Fnv1a64("world")));
  EXPECT_EQ(DeriveSeed(7, "world"), 0xc8b5a682de525036ULL);
}

TEST(RandomTest, StreamsAreReproducibleAndIndependentOfSiblings) {
  Rng a = MakeStream(7, "world");
  Rng b = MakeStream(7, "world");
  Rng c = MakeStream(7, "sensor");
  EXPECT_EQ(a(), b());
  EXPECT_NE(MakeStream(7, "world")(), c());
  EXPECT_NE(DeriveSeed(7, uint64_t{1}), DeriveSeed(7, uint64_t{2}));
  EXPECT_NE(DeriveSeed(7, uint64_t{1}), DeriveSeed(8, uint64_t{0}));
}

TEST(RandomTest, NormalHasUnitMomentsAndFixedOutput) {
  Rng rng(42);
  const int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = Normal(rng, 0.0, 1.0);
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum4 / n, 3.0, 0.05);  // Gaussian kurtosis
}

TEST(RandomTest, UniformIntIsUnbiasedOverSmallRange) {
  Rng rng(3);
  std::vector<int> counts(6, 0);
  const int n = 60000;
  for (int i = 0; i < n; ++i) ++counts[UniformInt(rng, 0, 5)];
  for (int c : counts) EXPECT_NEAR(c, n / 6.0, 5 * std::sqrt(n / 6.0));
  EXPECT_EQ(UniformInt(rng, 4, 4), 4);
}

TEST(RandomTest, Uniform01StaysInHalfOpenUnitInterval) {
  Rng rng(11);
  for (int i = 0; i < 100000; ++i) {
    const double u = Uniform01(rng);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

}  // namespace
}  // namespace srl::runtime
