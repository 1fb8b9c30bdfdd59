#include "runtime/run/window_file.h"

#include <string_view>
#include <vector>

#include "runtime/report/csv_cells.h"
#include "runtime/report/iteration_record.h"

namespace srl::runtime {
namespace {

// Columns of one block: "x1".."xd" and so on.
void AppendNames(std::string_view stem, Eigen::Index count, std::vector<std::string>& names) {
  for (Eigen::Index j = 0; j < count; ++j) names.push_back(std::string(stem) + std::to_string(j + 1));
}

// d from the header: the number of `x<j>` names, which must be followed by as many `next_x<j>`
// and then equal counts of `action<j>` and `sampled_action<j>`.
bool WidthsOf(const std::vector<std::string>& header, Eigen::Index& d, Eigen::Index& k) {
  const Eigen::Index cells = static_cast<Eigen::Index>(header.size());
  if (cells < 2 || header.front() != "rollout" || header.back() != "reward") return false;
  d = 0;
  while (1 + d < cells && header[1 + d] == std::string("x").append(std::to_string(d + 1))) ++d;
  k = (cells - 2 - 2 * d) / 2;
  if (d == 0 || k < 1 || 2 + 2 * d + 2 * k != cells) return false;
  std::vector<std::string> expected{"rollout"};
  AppendNames("x", d, expected);
  AppendNames("next_x", d, expected);
  AppendNames("action", k, expected);
  AppendNames("sampled_action", k, expected);
  expected.push_back("reward");
  return expected == header;
}

}  // namespace

std::string WindowCsv(const learn::SampleBatch& batch) {
  const Eigen::Index n = batch.x.rows(), d = batch.x.cols(), k = batch.actions.cols();
  const Eigen::MatrixXd& sampled = batch.sampled_actions.size() > 0 ? batch.sampled_actions
                                                                    : batch.actions;
  std::vector<std::string> names{"rollout"};
  AppendNames("x", d, names);
  AppendNames("next_x", d, names);
  AppendNames("action", k, names);
  AppendNames("sampled_action", k, names);
  names.push_back("reward");
  std::string out;
  for (size_t j = 0; j < names.size(); ++j) out += (j ? "," : "") + names[j];
  out += "\n";
  for (Eigen::Index i = 0; i < n; ++i) {
    out += std::to_string(batch.rollout_id[static_cast<size_t>(i)]);
    for (Eigen::Index j = 0; j < d; ++j) out.append(",").append(FormatDouble(batch.x(i, j)));
    for (Eigen::Index j = 0; j < d; ++j) out.append(",").append(FormatDouble(batch.x_next(i, j)));
    for (Eigen::Index j = 0; j < k; ++j) out.append(",").append(FormatDouble(batch.actions(i, j)));
    for (Eigen::Index j = 0; j < k; ++j) out.append(",").append(FormatDouble(sampled(i, j)));
    out.append(",").append(FormatDouble(batch.rewards[i])).append("\n");
  }
  return out;
}

std::optional<learn::SampleBatch> ParseWindowCsv(const std::string& text, std::string* error) {
  const std::vector<std::string> lines = SplitCsvLines(text);
  const auto header = lines.empty() ? std::nullopt : SplitCsvCells(lines[0]);
  Eigen::Index d = 0, k = 0;
  if (!header || !WidthsOf(*header, d, k)) {
    *error = "line 1: not a window header (rollout,x1..,next_x1..,action1..,sampled_action1..,reward)";
    return std::nullopt;
  }
  const Eigen::Index n = static_cast<Eigen::Index>(lines.size()) - 1;
  learn::SampleBatch batch;
  batch.x.resize(n, d);
  batch.x_next.resize(n, d);
  batch.actions.resize(n, k);
  batch.sampled_actions.resize(n, k);
  batch.rewards.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string where = "line " + std::to_string(i + 2) + ": ";
    const auto cells = SplitCsvCells(lines[static_cast<size_t>(i + 1)]);
    if (!cells || cells->size() != header->size()) {
      *error = where + (cells ? std::to_string(cells->size()) : std::string("unreadable")) +
               " cells, the header has " + std::to_string(header->size());
      return std::nullopt;
    }
    std::vector<double> v(cells->size());
    for (size_t j = 0; j < cells->size(); ++j) {
      if (!ParseCsvNumber((*cells)[j], v[j])) {
        *error = where + "'" + (*cells)[j] + "' is not a number";
        return std::nullopt;
      }
    }
    const int rollout = static_cast<int>(v[0]);
    if (v[0] != rollout || rollout < 0 ||
        (i > 0 && rollout != batch.rollout_id.back() && rollout != batch.rollout_id.back() + 1)) {
      *error = where + "roll-outs must be numbered 0, 1, ... with their rows together";
      return std::nullopt;
    }
    batch.rollout_id.push_back(rollout);
    Eigen::Index c = 1;
    for (Eigen::Index j = 0; j < d; ++j) batch.x(i, j) = v[c++];
    for (Eigen::Index j = 0; j < d; ++j) batch.x_next(i, j) = v[c++];
    for (Eigen::Index j = 0; j < k; ++j) batch.actions(i, j) = v[c++];
    for (Eigen::Index j = 0; j < k; ++j) batch.sampled_actions(i, j) = v[c++];
    batch.rewards[i] = v[c];
  }
  if (n == 0 || batch.rollout_id.front() != 0) {
    *error = n == 0 ? "no transitions" : "line 2: the first roll-out must be 0";
    return std::nullopt;
  }
  return batch;
}

}  // namespace srl::runtime
