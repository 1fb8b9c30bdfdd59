#include "runtime/run/latent_export.h"

#include <algorithm>
#include <filesystem>

#include "runtime/report/figures.h"
#include "runtime/report/latent_record.h"

namespace srl::runtime {
namespace {

// Rows x cols of the image at the start of each observation, or {0, 0}.
std::pair<int, int> ImageShape(const RunSetup& setup) {
  return {setup.observation_image_rows, setup.observation_image_cols};
}

}  // namespace

void WriteLatentOutputs(const RunSetup& setup, const FeatureStage& features,
                        const std::vector<const Rollout*>& rollouts, const std::string& folder) {
  const encode::Encoder* encoder = features.encoder();
  if (encoder == nullptr || rollouts.empty()) return;
  long rows = 0;
  for (const Rollout* r : rollouts) rows += r->steps();
  const int observation_size = static_cast<int>(rollouts.front()->observations.cols());
  const int state_columns =
      std::min<int>(kLatentStateColumns, static_cast<int>(rollouts.front()->states.cols()));
  Eigen::MatrixXd observations(rows, observation_size);
  LatentRecord record;
  record.states.resize(rows, state_columns);
  long row = 0;
  for (const Rollout* r : rollouts) {
    const int steps = r->steps();
    observations.middleRows(row, steps) = r->observations.topRows(steps);
    record.states.middleRows(row, steps) = r->states.topRows(steps).leftCols(state_columns);
    row += steps;
  }
  const std::vector<std::string> names = setup.world->state_names();
  record.state_names.assign(names.begin(), names.begin() + state_columns);
  record.latent = encoder->Encode(observations);
  const std::filesystem::path dir(folder);
  WriteLatentCsv(record, (dir / "latent.csv").string());
  WriteLatentScatter(ScatterFromLatent(setup.name, record), (dir / "latent").string());

  const auto [image_rows, image_cols] = ImageShape(setup);
  if (image_rows * image_cols == 0 || image_rows * image_cols > observation_size) return;
  const int count = static_cast<int>(std::min<long>(kReconstructionCount, rows));
  Eigen::MatrixXd picked(count, observation_size);
  for (int k = 0; k < count; ++k) picked.row(k) = observations.row(k * rows / count);
  const Eigen::MatrixXd rebuilt = encoder->Reconstruct(picked);
  const int pixels = image_rows * image_cols;
  ReconstructionGridOptions options;
  options.upscale = std::max(1, 80 / std::max(image_rows, image_cols));
  options.range = std::max(picked.leftCols(pixels).cwiseAbs().maxCoeff(), 1e-12);
  WriteReconstructionGrid(picked.leftCols(pixels), rebuilt.leftCols(pixels), image_cols,
                          image_rows, (dir / "reconstructions.png").string(), options);
}

}  // namespace srl::runtime
