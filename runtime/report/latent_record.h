// latent.csv: the encoder's latent codes of a run's samples beside the true world states they
// came from, written at the end of a run, read back for latent-space figures.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "runtime/report/figures.h"

namespace srl::runtime {

struct LatentRecord {
  std::vector<std::string> state_names;  // e.g. {"theta", "theta_dot"}
  Eigen::MatrixXd latent;                // N x d
  Eigen::MatrixXd states;                // N x state_names.size()
};

/// Header `z1,...,zd,<state names>`, then one row per sample, numbers by FormatDouble
/// (read back bit-exactly). @throws std::invalid_argument when row counts or the number of
/// state names disagree, or a state name is empty or holds ',' or a newline.
std::string LatentCsv(const LatentRecord& record);
/// Writes LatentCsv(record) to `path` atomically (a run writes <run folder>/latent.csv).
/// @throws std::invalid_argument as LatentCsv, std::runtime_error on I/O failure.
void WriteLatentCsv(const LatentRecord& record, const std::string& path);
/// Parses LatentCsv output; nullopt with *error ("line K: ...") on any malformed line.
std::optional<LatentRecord> ParseLatentCsv(const std::string& text, std::string* error);
/// The scatter of a record coloured by each state column (angles wrapped for display
/// where the name says theta, i.e. ends in "theta": to (-pi, pi]; "thetadot" is a rate and
/// stays as it is). Wrapped columns are marked cyclic.
LatentScatter ScatterFromLatent(const std::string& title, const LatentRecord& record);

}  // namespace srl::runtime
