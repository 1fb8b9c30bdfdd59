#include "runtime/encode/schedule.h"

#include <gtest/gtest.h>

#include <vector>

namespace srl::runtime::encode {
namespace {

// Samples of iterations 0 (initial roll-outs) to 4, two per iteration.
const std::vector<int> kIterations = {0, 0, 1, 1, 2, 2, 3, 3, 4, 4};

TEST(ScheduleTest, OnceTrainsOnTheInitialRolloutsOnly) {
  ScheduleConfig config;
  config.schedule = RetrainSchedule::kOnce;
  EXPECT_TRUE(ShouldTrain(config, 0));
  EXPECT_FALSE(ShouldTrain(config, 1));
  const TrainingSelection selection = SelectTrainingSamples(config, kIterations, 4);
  EXPECT_EQ(selection.rows, (std::vector<Eigen::Index>{0, 1}));
  EXPECT_EQ(selection.weights, Eigen::VectorXd::Ones(2));
}

TEST(ScheduleTest, EachIterationUsesTheWindow) {
  ScheduleConfig config;
  config.schedule = RetrainSchedule::kEachIteration;
  config.window_iterations = 3;
  EXPECT_TRUE(ShouldTrain(config, 5));
  const TrainingSelection selection = SelectTrainingSamples(config, kIterations, 4);
  EXPECT_EQ(selection.rows, (std::vector<Eigen::Index>{4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(selection.weights, Eigen::VectorXd::Ones(6));
  // Early on the window holds whatever exists; samples newer than `current` are left out.
  EXPECT_EQ(SelectTrainingSamples(config, kIterations, 1).rows,
            (std::vector<Eigen::Index>{0, 1, 2, 3}));
}

TEST(ScheduleTest, AllDataWeightsRecentIterations) {
  ScheduleConfig config;
  config.schedule = RetrainSchedule::kAllData;
  const TrainingSelection selection = SelectTrainingSamples(config, kIterations, 4);
  EXPECT_EQ(selection.rows.size(), 10u);
  Eigen::VectorXd expected(10);
  expected << 1, 1, 1, 1, 1, 1, 2, 2, 3, 3;
  EXPECT_EQ(selection.weights, expected);
}

TEST(ScheduleTest, BuildTrainingSetCopiesRowsAndMultipliesWeights) {
  TransitionData all;
  all.obs = Eigen::MatrixXd::Zero(10, 2);
  all.obs.col(0) = Eigen::VectorXd::LinSpaced(10, 0, 9);
  all.actions = all.obs.leftCols(1);
  all.next_obs = all.obs;
  all.weights = Eigen::VectorXd::Constant(10, 0.5);
  ScheduleConfig config;
  config.schedule = RetrainSchedule::kAllData;
  const TransitionData set = BuildTrainingSet(all, SelectTrainingSamples(config, kIterations, 3));
  ASSERT_EQ(set.obs.rows(), 8);
  EXPECT_EQ(set.obs(7, 0), 7.0);
  EXPECT_EQ(set.actions(6, 0), 6.0);
  EXPECT_EQ(set.weights[7], 1.5);
  EXPECT_EQ(set.weights[0], 0.5);
}

TEST(ScheduleTest, EmptySelectionAndBadConfigAreRejected) {
  ScheduleConfig config;
  config.schedule = RetrainSchedule::kEachIteration;
  EXPECT_THROW(SelectTrainingSamples(config, std::vector<int>{5, 6}, 2), std::invalid_argument);
  config.window_iterations = 0;
  EXPECT_THROW(SelectTrainingSamples(config, kIterations, 2), std::invalid_argument);
  EXPECT_EQ(ParseRetrainSchedule("all_data"), RetrainSchedule::kAllData);
  EXPECT_EQ(ParseRetrainSchedule("sometimes"), std::nullopt);
}

}  // namespace
}  // namespace srl::runtime::encode
