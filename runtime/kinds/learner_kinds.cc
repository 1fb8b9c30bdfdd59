// learner npreps.
#include "runtime/kinds/kind_tables.h"

namespace srl::runtime::kinds {

void AddLearnerKinds(std::vector<KindEntry>& entries) {
  KindEntry e;
  e.keyword = "learner";
  e.type = "npreps";
  e.doc = "Non-parametric REPS with a random-Fourier-feature Gaussian policy.";
  e.fields = KeysOf<learn::NpRepsConfig>({ReferenceKey(
      "features", "the encoder or sensor whose output is the state", {"encoder", "sensor"})});
  e.ordered = {{"lambda_min", "lambda_max"}};
  e.make_learner = [](const lang::ComponentSpec& learner) {
    const learn::NpRepsConfig config = ReadConfig<learn::NpRepsConfig>(learner);
    ThrowIfInvalid(learner, config.Validate());
    return config;
  };
  entries.push_back(std::move(e));
}

}  // namespace srl::runtime::kinds
