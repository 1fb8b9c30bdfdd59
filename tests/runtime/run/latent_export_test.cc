#include "runtime/run/latent_export.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "lang/frontend.h"
#include "runtime/core/atomic_file.h"
#include "runtime/report/latent_record.h"
#include "runtime/run/run_loop.h"

namespace srl::runtime {
namespace {

namespace fs = std::filesystem;

class NullObserver : public RunObserver {};

class LatentExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("srl-latent-" + std::to_string(::getpid()));
    fs::remove_all(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  RunOutcome RunTiny(const std::string& file) {
    lang::DiagnosticSink sink;
    auto experiment = lang::LoadExperiment(file, {}, sources_, sink);
    EXPECT_TRUE(experiment) << lang::RenderAll(sink);
    RunOptions options;
    options.folder = folder_.string();
    NullObserver observer;
    return ExecuteRun(experiment->runs.front(), options, observer);
  }

  lang::SourceSet sources_;
  fs::path folder_;
};

TEST_F(LatentExportTest, EncoderRunWritesLatentCodesBesideTheTrueStates) {
  const RunOutcome outcome = RunTiny("experiments/tiny/vae.srl");
  ASSERT_EQ(outcome.status, RunStatus::kCompleted);
  std::string error;
  const auto record = ParseLatentCsv(ReadFile((folder_ / "latent.csv").string()), &error);
  ASSERT_TRUE(record) << error;
  EXPECT_EQ(record->state_names, (std::vector<std::string>{"theta", "thetadot"}));
  EXPECT_EQ(record->latent.cols(), 2);  // the tiny VAE's latent size
  EXPECT_EQ(record->latent.rows(), record->states.rows());
  EXPECT_GT(record->latent.rows(), 0);
  EXPECT_TRUE(record->latent.allFinite());
  // Pendulum states start hanging: theta near pi somewhere in the window.
  EXPECT_GT(record->states.col(0).maxCoeff(), 2.0);

  EXPECT_TRUE(fs::exists(folder_ / "latent.svg"));
  EXPECT_FALSE(cv::imread((folder_ / "latent.png").string()).empty());
  const cv::Mat picture = cv::imread((folder_ / "reconstructions.png").string(),
                                     cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(picture.empty());
  EXPECT_GT(picture.cols, picture.rows);  // inputs in one row, reconstructions below
}

TEST_F(LatentExportTest, RawFeatureRunWritesNoLatentCodes) {
  const RunOutcome outcome = RunTiny("experiments/tiny/pendulum_state.srl");
  ASSERT_EQ(outcome.status, RunStatus::kCompleted);
  EXPECT_FALSE(fs::exists(folder_ / "latent.csv"));
  EXPECT_FALSE(fs::exists(folder_ / "reconstructions.png"));
  EXPECT_FALSE(fs::exists(folder_ / "latent.png"));
}

}  // namespace
}  // namespace srl::runtime
