#include "runtime/run/run_state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "runtime/core/random.h"
#include "runtime/sense/state_sensor.h"

namespace srl::runtime {
namespace {

constexpr uint64_t kHash = 0x1234abcd;

// A state after one update: its timings and both search optima, with values that only read
// back exactly if stored bit for bit.
RunState OneUpdate() {
  RunState state;
  state.completed_iterations = 1;
  StageTimes t;
  t.iteration = 1;
  t.cv_s = 0.25;
  t.cv_evaluations = 71;
  t.policy_evaluations = 104;
  state.times.push_back(t);
  state.encoder_file = "encoder-1.weights";
  state.cv_theta = Eigen::Vector3d(-0.1, std::nextafter(0.3, 1.0), std::log(0.0182));
  state.policy_theta = Eigen::Vector3d(0.7, std::log(11.0), -std::numeric_limits<double>::min());
  return state;
}

// `bytes` with its trailing checksum recomputed over everything before it.
std::string Resealed(std::string bytes) {
  const uint64_t checksum = Fnv1a64(std::string_view(bytes.data(), bytes.size() - 8));
  std::memcpy(bytes.data() + bytes.size() - 8, &checksum, sizeof(checksum));
  return bytes;
}

TEST(RunStateTest, SearchOptimaAndEvaluationCountsReadBackBitForBit) {
  const RunState state = OneUpdate();
  RunState loaded;
  std::string error;
  ASSERT_TRUE(DeserializeRunState(SerializeRunState(state, kHash), kHash, StateSensor(), &loaded,
                                  &error))
      << error;
  EXPECT_TRUE(loaded.cv_theta == state.cv_theta);
  EXPECT_TRUE(loaded.policy_theta == state.policy_theta);
  ASSERT_EQ(loaded.times.size(), 1u);
  EXPECT_EQ(loaded.times[0].cv_evaluations, 71);
  EXPECT_EQ(loaded.times[0].policy_evaluations, 104);
  EXPECT_EQ(loaded.encoder_file, state.encoder_file);
  // Before the first update both optima are empty, and read back empty.
  RunState fresh;
  fresh.completed_iterations = 0;
  ASSERT_TRUE(
      DeserializeRunState(SerializeRunState(fresh, kHash), kHash, StateSensor(), &loaded, &error))
      << error;
  EXPECT_EQ(loaded.cv_theta.size(), 0);
  EXPECT_EQ(loaded.policy_theta.size(), 0);
}

// Format 2 had neither the optima (two matrices at the end) nor the evaluation counts (two
// int32 after each iteration's seconds): such a checkpoint still reads, with both empty.
TEST(RunStateTest, FormatTwoReadsWithoutOptima) {
  const RunState state = OneUpdate();
  std::string bytes = SerializeRunState(state, kHash);
  const size_t matrices = 2 * (8 + 8 + 3 * 8), encoder = 8 + state.encoder_file.size();
  const size_t payload_end = bytes.size() - 8;
  bytes.erase(payload_end - matrices, matrices);
  bytes.erase(payload_end - matrices - encoder - 8, 8);
  const uint32_t version = 2;
  std::memcpy(bytes.data() + 8, &version, sizeof(version));
  RunState loaded;
  std::string error;
  ASSERT_TRUE(DeserializeRunState(Resealed(bytes), kHash, StateSensor(), &loaded, &error))
      << error;
  EXPECT_EQ(loaded.completed_iterations, 1);
  EXPECT_EQ(loaded.cv_theta.size(), 0);
  EXPECT_EQ(loaded.policy_theta.size(), 0);
  ASSERT_EQ(loaded.times.size(), 1u);
  EXPECT_EQ(loaded.times[0].cv_s, 0.25);
  EXPECT_EQ(loaded.times[0].cv_evaluations, 0);
  EXPECT_EQ(loaded.encoder_file, state.encoder_file);
}

TEST(RunStateTest, UnknownFormatVersionIsRefused) {
  for (const uint32_t version : {1u, 4u}) {
    std::string bytes = SerializeRunState(OneUpdate(), kHash);
    std::memcpy(bytes.data() + 8, &version, sizeof(version));
    RunState loaded;
    std::string error;
    EXPECT_FALSE(DeserializeRunState(Resealed(bytes), kHash, StateSensor(), &loaded, &error));
    EXPECT_EQ(error, "other format version");
  }
}

}  // namespace
}  // namespace srl::runtime
