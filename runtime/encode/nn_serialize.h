// Weight files: a versioned binary container of named matrices with a checksum, written to a
// temporary file and renamed. Layout (little-endian):
//   "SRLW" | u32 version | u64 payload bytes | u64 FNV-1a of payload | payload
//   payload = string kind | u32 count | count x (string name | i64 rows | i64 cols | f64 data)
//   string = u32 length | bytes
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace srl::runtime::encode {

inline constexpr uint32_t kWeightFileVersion = 1;

/// A weight file that cannot be used: missing, truncated, corrupt, other version or kind.
class WeightFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The contents of a weight file: the encoder's kind and its named arrays (column-major).
struct WeightFile {
  std::string kind;
  std::vector<std::pair<std::string, Eigen::MatrixXd>> arrays;

  void Add(std::string name, Eigen::MatrixXd array);
  /// @throws WeightFileError when `name` is missing.
  const Eigen::MatrixXd& Get(const std::string& name) const;
};

/// Serialises to bytes / parses bytes. Parse checks every length against the bytes present.
std::string SerializeWeightFile(const WeightFile& file);
/// @throws WeightFileError naming `origin` and what is wrong.
WeightFile ParseWeightFile(const std::string& bytes, const std::string& origin);

/// @throws std::runtime_error when the file cannot be written.
void SaveWeightFile(const WeightFile& file, const std::filesystem::path& path);
/// @throws WeightFileError when the file is missing or unusable.
WeightFile LoadWeightFile(const std::filesystem::path& path);

}  // namespace srl::runtime::encode
