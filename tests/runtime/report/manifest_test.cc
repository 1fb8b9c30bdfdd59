#include "runtime/report/manifest.h"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

namespace srl::runtime {
namespace {

TEST(ManifestTest, JsonRoundTripsAllFields) {
  Manifest m;
  m.run_name = "fig4/vae5/seed-2";
  m.experiment = "fig4";
  m.experiment_file = "experiments/fig4_encoders.srl";
  m.variant = "vae5";
  m.seed_index = 2;
  m.seed = 18446744073709551557ULL;
  m.config_hash = "0123456789abcdef";
  m.canonical_config = "world.pendulum.mass = 10\n";
  m.iterations_planned = 20;
  m.iterations_completed = 7;
  m.status = RunStatus::kFailed;
  m.failure = RunFailure{"learn.dual", "ipopt: Infeasible_Problem_Detected", 7};
  FillBuildInfo(m);
  m.libraries = {{"eigen", "3.4.0"}, {"ipopt", "3.11.9"}};
  m.host = "node1";
  m.started_at = "2026-12-14T18:00:00Z";
  m.finished_at = "2026-12-14T18:05:00Z";
  m.wall_seconds = 300.5;
  m.final_reward = -28.5;
  m.copied_from = "fig4/vae5/seed-2";
  m.checksums = {{"curve.csv", "00112233445566ff"}, {"final_policy.csv", "8899aabbccddeeff"}};
  const std::string json = ManifestJson(m);
  std::string error;
  const auto parsed = ParseManifestJson(json, &error);
  ASSERT_TRUE(parsed) << error;
  EXPECT_EQ(ManifestJson(*parsed), json);
  EXPECT_EQ(parsed->seed, m.seed);
  ASSERT_TRUE(parsed->failure);
  EXPECT_EQ(parsed->failure->stage, "learn.dual");
  EXPECT_EQ(parsed->copied_from, "fig4/vae5/seed-2");
  EXPECT_EQ(parsed->checksums, m.checksums);
  m.copied_from.clear();  // a computed run has no such key
  EXPECT_EQ(ManifestJson(m).find("copied_from"), std::string::npos);
  m.checksums.clear();  // nor a run that has not completed
  EXPECT_EQ(ManifestJson(m).find("checksums"), std::string::npos);
}

// A manifest that parses but was altered (a value edited, as a bit flip or a hand edit does)
// is named by its own checksum; one written before manifests had one still parses.
TEST(ManifestTest, AlteredValueIsCaughtByTheManifestsOwnChecksum) {
  Manifest m;
  m.run_name = "fig4/vae5/seed-2";
  m.status = RunStatus::kCompleted;
  m.iterations_planned = m.iterations_completed = 20;
  m.final_reward = -28.5;
  m.wall_seconds = 300.5;
  m.checksums = {{"curve.csv", "00112233445566ff"}};
  const std::string json = ManifestJson(m);
  ASSERT_NE(json.find("\"manifest_checksum\": \""), std::string::npos);
  std::string error;
  ASSERT_TRUE(ParseManifestJson(json, &error)) << error;
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"-28.5", "-18.5"}, {"\"completed\"", "\"failed\""}, {"5566ff", "5566fe"}}) {
    std::string altered = json;
    altered.replace(altered.find(from), from.size(), to);
    error.clear();
    EXPECT_FALSE(ParseManifestJson(altered, &error)) << from;
    EXPECT_EQ(error.rfind("checksum mismatch (manifest_checksum records ", 0), 0u) << error;
  }
  // Without the key (older manifests): taken as it parses.
  const size_t key = json.find(",\n  \"manifest_checksum\"");
  ASSERT_NE(key, std::string::npos);
  const std::string older = json.substr(0, key) + "\n}\n";
  ASSERT_TRUE(ParseManifestJson(older, &error)) << error;
}

TEST(ManifestTest, MalformedJsonIsAnErrorNotACrash) {
  std::string error;
  EXPECT_FALSE(ParseManifestJson("{\"run\": ", &error));
  EXPECT_FALSE(error.empty());
  EXPECT_FALSE(ParseManifestJson("{}", &error));
  EXPECT_FALSE(ParseManifestJson("[1,2]", &error));
}

TEST(ManifestTest, TimestampsAreIso8601Utc) {
  const std::string now = UtcNowIso8601();
  ASSERT_EQ(now.size(), 20u);
  EXPECT_EQ(now[4], '-');
  EXPECT_EQ(now[10], 'T');
  EXPECT_EQ(now.back(), 'Z');
}

}  // namespace
}  // namespace srl::runtime
