#include "runtime/report/iteration_record.h"

#include <algorithm>

#include <charconv>
#include <cmath>
#include <functional>
#include <sstream>

#include "runtime/report/csv_cells.h"

namespace srl::runtime {
namespace {

// One column: its name, how to print it from a record, how to read it back.
struct Column {
  const char* name;
  std::function<std::string(const IterationRecord&)> get;
  std::function<bool(const std::string&, IterationRecord&)> set;
};

bool ParseDouble(const std::string& text, double& out) {
  if (text == "nan") return out = std::nan(""), true;
  if (text == "inf") return out = INFINITY, true;
  if (text == "-inf") return out = -INFINITY, true;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && ptr == text.data() + text.size();
}

bool ParseInt(const std::string& text, int& out) {
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && ptr == text.data() + text.size();
}

#define SRL_INT_COLUMN(field)                                                    \
  Column{#field, [](const IterationRecord& r) { return std::to_string(r.field); }, \
         [](const std::string& s, IterationRecord& r) { return ParseInt(s, r.field); }}
#define SRL_DOUBLE_COLUMN(field)                                                \
  Column{#field, [](const IterationRecord& r) { return FormatDouble(r.field); }, \
         [](const std::string& s, IterationRecord& r) { return ParseDouble(s, r.field); }}

// A space-separated list of numbers, kept as its text (no comma, quote or line break).
#define SRL_LIST_COLUMN(field)                                               \
  Column{#field, [](const IterationRecord& r) { return r.field; },           \
         [](const std::string& s, IterationRecord& r) {                      \
           r.field = s;                                                      \
           return s.find_first_of(",\"\n") == std::string::npos;            \
         }}

const std::vector<Column>& Columns() {
  static const std::vector<Column> columns = {
      SRL_INT_COLUMN(iteration),
      SRL_INT_COLUMN(rollouts),
      SRL_INT_COLUMN(samples),
      SRL_DOUBLE_COLUMN(eval_reward),
      SRL_DOUBLE_COLUMN(eval_reward_std),
      SRL_DOUBLE_COLUMN(eval_mean_policy_reward),
      SRL_DOUBLE_COLUMN(eval_mean_steps),
      SRL_DOUBLE_COLUMN(kl),
      SRL_DOUBLE_COLUMN(eta),
      SRL_DOUBLE_COLUMN(ess),
      SRL_DOUBLE_COLUMN(feature_violation),
      SRL_DOUBLE_COLUMN(dual_value),
      Column{"solver_status", [](const IterationRecord& r) { return r.solver_status; },
             [](const std::string& s, IterationRecord& r) {
               r.solver_status = s;
               return s.find_first_of(",\"\n") == std::string::npos;
             }},
      SRL_INT_COLUMN(solver_iterations),
      SRL_DOUBLE_COLUMN(lambda),
      SRL_DOUBLE_COLUMN(policy_noise_std),
      SRL_DOUBLE_COLUMN(policy_prior_std),
      SRL_DOUBLE_COLUMN(policy_std_mean),
      SRL_DOUBLE_COLUMN(policy_std_min),
      SRL_DOUBLE_COLUMN(policy_std_max),
      SRL_DOUBLE_COLUMN(at_limit),
      SRL_DOUBLE_COLUMN(policy_kl),
      SRL_DOUBLE_COLUMN(gp_mean_gap),
      SRL_DOUBLE_COLUMN(gp_std_ratio),
      SRL_LIST_COLUMN(state_lengths),
      SRL_LIST_COLUMN(embedding_lengths),
      SRL_INT_COLUMN(bellman_rank),
      SRL_DOUBLE_COLUMN(bellman_effective_rank),
      SRL_DOUBLE_COLUMN(encoder_loss),
      SRL_DOUBLE_COLUMN(encoder_reconstruction),
  };
  return columns;
}

#undef SRL_INT_COLUMN
#undef SRL_DOUBLE_COLUMN
#undef SRL_LIST_COLUMN

}  // namespace

std::string FormatDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, ptr);
}

std::string CurveCsv(const std::vector<IterationRecord>& records) {
  std::string out;
  const auto& columns = Columns();
  for (size_t c = 0; c < columns.size(); ++c) {
    if (c) out += ',';
    out += columns[c].name;
  }
  out += '\n';
  for (const IterationRecord& record : records) {
    for (size_t c = 0; c < columns.size(); ++c) {
      if (c) out += ',';
      out += columns[c].get(record);
    }
    out += '\n';
  }
  return out;
}

std::optional<std::vector<IterationRecord>> ParseCurveCsv(const std::string& text,
                                                          std::string* error) {
  const std::vector<std::string> lines = SplitCsvLines(text);
  const auto& columns = Columns();
  // The header names the columns, so a record written before a column was added still reads
  // (the missing column keeps its default); an unknown or repeated name is an error.
  std::optional<std::vector<std::string>> header;
  if (!lines.empty()) header = SplitCsvCells(lines[0]);
  std::vector<const Column*> order;
  for (const std::string& name : header ? *header : std::vector<std::string>{}) {
    const Column* found = nullptr;
    for (const Column& column : columns) {
      if (name == column.name) found = &column;
    }
    if (found == nullptr || std::find(order.begin(), order.end(), found) != order.end()) {
      order.clear();
      break;
    }
    order.push_back(found);
  }
  if (order.empty() || order.front() != &columns.front()) {
    *error = "missing or unexpected header";
    return std::nullopt;
  }
  std::vector<IterationRecord> records;
  for (size_t i = 1; i < lines.size(); ++i) {
    const auto cells = SplitCsvCells(lines[i]);
    IterationRecord record;
    bool ok = cells && cells->size() == order.size();
    for (size_t c = 0; ok && c < order.size(); ++c) ok = order[c]->set((*cells)[c], record);
    if (!ok) {
      *error = "malformed row at line " + std::to_string(i + 1);
      return std::nullopt;
    }
    records.push_back(record);
  }
  return records;
}

std::string TimingsCsv(const std::vector<StageTimes>& times) {
  std::ostringstream out;
  out << "iteration,encoder_s,kernels_s,cv_s,embedding_s,dual_s,policy_s,evaluate_s,collect_s,"
         "cv_evaluations,policy_evaluations\n";
  for (const StageTimes& t : times) {
    out << t.iteration << ',' << FormatDouble(t.encoder_s) << ',' << FormatDouble(t.kernels_s)
        << ',' << FormatDouble(t.cv_s) << ',' << FormatDouble(t.embedding_s) << ','
        << FormatDouble(t.dual_s) << ',' << FormatDouble(t.policy_s) << ','
        << FormatDouble(t.evaluate_s) << ',' << FormatDouble(t.collect_s) << ','
        << t.cv_evaluations << ',' << t.policy_evaluations << '\n';
  }
  return out.str();
}

}  // namespace srl::runtime
