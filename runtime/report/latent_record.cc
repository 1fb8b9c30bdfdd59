#include "runtime/report/latent_record.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "runtime/core/atomic_file.h"
#include "runtime/report/csv_cells.h"
#include "runtime/report/iteration_record.h"

namespace srl::runtime {
namespace {

bool Fail(std::string* error, int line, const std::string& message) {
  if (error) *error = "line " + std::to_string(line) + ": " + message;
  return false;
}

// Column name of latent dimension `index` (from 0): z1, z2, ...
std::string LatentName(int index) {
  std::string name = std::to_string(index + 1);
  name.insert(name.begin(), 'z');
  return name;
}

// The header: z1..zd, then at least zero state names; fills the latent width and the names.
bool ParseHeader(const std::string& line, int& latent_dims, std::vector<std::string>& names,
                 std::string* error) {
  const std::vector<std::string> cells = SplitCsvCells(line).value_or(std::vector<std::string>{});
  latent_dims = 0;
  while (latent_dims < static_cast<int>(cells.size()) &&
         cells[latent_dims] == LatentName(latent_dims)) {
    ++latent_dims;
  }
  if (latent_dims == 0) return Fail(error, 1, "header must start with z1");
  for (size_t i = latent_dims; i < cells.size(); ++i) {
    if (cells[i].empty()) return Fail(error, 1, "empty column name " + std::to_string(i + 1));
    names.push_back(cells[i]);
  }
  return true;
}

// Display angle in (-pi, pi].
double WrapAngle(double radians) {
  if (!std::isfinite(radians)) return radians;
  double wrapped = std::remainder(radians, 2 * std::numbers::pi);  // in [-pi, pi]
  if (wrapped <= -std::numbers::pi) wrapped += 2 * std::numbers::pi;
  return wrapped;
}

bool IsAngleName(const std::string& name) {
  const std::string suffix = "theta";
  return name.size() >= suffix.size() &&
         name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::string LatentCsv(const LatentRecord& record) {
  const Eigen::Index n = record.latent.rows();
  if (record.states.rows() != n ||
      record.states.cols() != static_cast<Eigen::Index>(record.state_names.size()) ||
      record.latent.cols() < 1) {
    throw std::invalid_argument(
        "latent.csv: " + std::to_string(n) + " x " + std::to_string(record.latent.cols()) +
        " latent codes, " + std::to_string(record.states.rows()) + " x " +
        std::to_string(record.states.cols()) + " states and " +
        std::to_string(record.state_names.size()) + " state names do not fit together");
  }
  std::string out;
  for (Eigen::Index j = 0; j < record.latent.cols(); ++j) {
    if (j > 0) out += ',';
    out += LatentName(static_cast<int>(j));
  }
  for (const std::string& name : record.state_names) {
    if (name.empty() || name.find_first_of(",\n\r") != std::string::npos) {
      throw std::invalid_argument("latent.csv: bad state name '" + name + "'");
    }
    out += ',';
    out += name;
  }
  out += '\n';
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < record.latent.cols(); ++j) {
      if (j > 0) out += ',';
      out += FormatDouble(record.latent(i, j));
    }
    for (Eigen::Index j = 0; j < record.states.cols(); ++j) {
      out += ',';
      out += FormatDouble(record.states(i, j));
    }
    out += '\n';
  }
  return out;
}

void WriteLatentCsv(const LatentRecord& record, const std::string& path) {
  WriteFileAtomically(path, LatentCsv(record));
}

std::optional<LatentRecord> ParseLatentCsv(const std::string& text, std::string* error) {
  const std::vector<std::string> lines = SplitCsvLines(text);
  if (lines.empty()) return Fail(error, 1, "empty file, expected a header"), std::nullopt;
  LatentRecord record;
  int dims = 0;
  if (!ParseHeader(lines[0], dims, record.state_names, error)) return std::nullopt;
  const int columns = dims + static_cast<int>(record.state_names.size());
  const Eigen::Index n = static_cast<Eigen::Index>(lines.size()) - 1;
  record.latent.resize(n, dims);
  record.states.resize(n, columns - dims);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int line_number = static_cast<int>(i) + 2;
    const std::optional<std::vector<std::string>> row = SplitCsvCells(lines[i + 1]);
    if (!row) return Fail(error, line_number, "malformed quoted cell"), std::nullopt;
    const std::vector<std::string>& cells = *row;
    if (static_cast<int>(cells.size()) != columns) {
      Fail(error, line_number,
           std::to_string(cells.size()) + " cells, expected " + std::to_string(columns));
      return std::nullopt;
    }
    for (int j = 0; j < columns; ++j) {
      double value = 0;
      if (!ParseCsvNumber(cells[j], value)) {
        Fail(error, line_number,
             "column " + std::to_string(j + 1) + ": '" + cells[j] + "' is not a number");
        return std::nullopt;
      }
      (j < dims ? record.latent(i, j) : record.states(i, j - dims)) = value;
    }
  }
  return record;
}

LatentScatter ScatterFromLatent(const std::string& title, const LatentRecord& record) {
  LatentScatter scatter;
  scatter.title = title;
  const Eigen::Index n = record.latent.rows();
  scatter.points = Eigen::MatrixXd::Zero(n, 3);
  const Eigen::Index used = std::min<Eigen::Index>(3, record.latent.cols());
  scatter.points.leftCols(used) = record.latent.leftCols(used);
  for (size_t j = 0; j < record.state_names.size(); ++j) {
    Eigen::VectorXd values = record.states.col(static_cast<Eigen::Index>(j));
    const bool angle = IsAngleName(record.state_names[j]);
    if (angle) {
      for (double& v : values) v = WrapAngle(v);
    }
    scatter.colourings.emplace_back(record.state_names[j], values);
    scatter.cyclic.push_back(angle);
  }
  return scatter;
}

}  // namespace srl::runtime
