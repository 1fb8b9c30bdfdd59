#include "runtime/run/feature_stage.h"

#include "runtime/core/random.h"
#include "runtime/learn/rff_policy.h"

namespace srl::runtime {

encode::TransitionData TransitionsOf(const std::vector<const Rollout*>& rollouts) {
  long steps = 0;
  for (const Rollout* r : rollouts) steps += r->steps();
  encode::TransitionData data;
  if (rollouts.empty()) return data;
  data.obs.resize(steps, rollouts.front()->observations.cols());
  data.next_obs.resize(steps, rollouts.front()->observations.cols());
  data.actions.resize(steps, rollouts.front()->actions.cols());
  long row = 0;
  for (const Rollout* r : rollouts) {
    const int t = r->steps();
    data.obs.middleRows(row, t) = r->observations.topRows(t);
    data.next_obs.middleRows(row, t) = r->observations.bottomRows(t);
    data.actions.middleRows(row, t) = r->actions;
    row += t;
  }
  return data;
}

FeatureStage::FeatureStage(const RunSetup& setup) : setup_(setup) {
  if (!setup.encoder) return;
  // A shared encoder starts from weights that depend only on its configuration.
  Rng init = setup.encoder->shared && setup.encoder->schedule.schedule ==
                                          encode::RetrainSchedule::kOnce
                 ? MakeStream(setup.encoder->shared_seed, "encoder-init")
                 : MakeStream(setup.seed, "encoder-init");
  encoder_ = encode::MakeEncoder(setup.encoder->config, init);
}

Featurizer FeatureStage::featurizer() const {
  if (!encoder_) return IdentityFeaturizer();
  const encode::Encoder* encoder = encoder_.get();
  return [encoder](const Eigen::MatrixXd& observations) { return encoder->Encode(observations); };
}

Eigen::MatrixXd FeatureStage::Features(const Eigen::MatrixXd& observations) const {
  return encoder_ ? encoder_->Encode(observations) : observations;
}

encode::TransitionData FeatureStage::SharedExplorationData() const {
  // Exploration roll-outs drawn from the encoder's own seed: the same for every run seed.
  const learn::GaussianInitialPolicy explore(setup_.world->action_limit(),
                                             setup_.learner.initial_std_fraction);
  RolloutOptions options;
  options.seed = DeriveSeed(setup_.encoder->shared_seed, "encoder-data");
  options.count = setup_.loop.initial_rollouts;
  const std::vector<Rollout> rollouts =
      CollectRollouts(*setup_.world, *setup_.sensor, IdentityFeaturizer(), explore, options);
  std::vector<const Rollout*> pointers;
  for (const Rollout& r : rollouts) pointers.push_back(&r);
  return TransitionsOf(pointers);
}

std::optional<encode::TrainSummary> FeatureStage::Refit(const RunState& state, int iteration) {
  if (!encoder_) return std::nullopt;
  const encode::ScheduleConfig& schedule = setup_.encoder->schedule;
  // The schedule counts iterations of collected data: 0 = the initial roll-outs, which is
  // the newest data before update 1.
  const int newest = iteration - 1;
  if (!encode::ShouldTrain(schedule, newest)) return std::nullopt;
  const bool shared = setup_.encoder->shared && schedule.schedule == encode::RetrainSchedule::kOnce;
  encode::TransitionData data;
  Rng rng = shared ? MakeStream(setup_.encoder->shared_seed, "encoder-train")
                   : Rng(DeriveSeed(DeriveSeed(setup_.seed, "encoder-train"),
                                    static_cast<uint64_t>(iteration)));
  if (shared) {
    data = SharedExplorationData();
  } else {
    std::vector<const Rollout*> rollouts;
    std::vector<int> sample_iteration;
    for (const StoredRollout& r : state.rollouts) {
      rollouts.push_back(&r.data);
      sample_iteration.insert(sample_iteration.end(), r.data.steps(), r.iteration);
    }
    const encode::TrainingSelection selection =
        encode::SelectTrainingSamples(schedule, sample_iteration, newest);
    data = encode::BuildTrainingSet(TransitionsOf(rollouts), selection);
  }
  return encoder_->Train(data, setup_.encoder->config.training, rng);
}

void FeatureStage::Save(const std::string& path) const {
  if (encoder_) encoder_->Save(path);
}

void FeatureStage::Load(const std::string& path) {
  if (encoder_ && !path.empty()) encoder_->Load(path);
}

}  // namespace srl::runtime
