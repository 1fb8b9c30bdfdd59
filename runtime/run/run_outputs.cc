#include "runtime/run/run_outputs.h"

#include <filesystem>
#include <system_error>

#include "lang/graph_spec.h"
#include "runtime/core/atomic_file.h"

namespace srl::runtime {
namespace {

namespace fs = std::filesystem;

}  // namespace

const std::vector<std::string>& CheckedRunFiles() {
  static const std::vector<std::string> files = {"curve.csv", "final_policy.csv", "latent.csv"};
  return files;
}

std::string FileChecksum(std::string_view bytes) { return lang::HashHex(lang::Fnv1a64(bytes)); }

std::map<std::string, std::string> ChecksumRunFiles(const std::string& folder) {
  std::map<std::string, std::string> checksums;
  for (const std::string& name : CheckedRunFiles()) {
    const fs::path path = fs::path(folder) / name;
    std::error_code ec;
    if (!fs::exists(path, ec)) continue;
    checksums[name] = FileChecksum(ReadFile(path.string()));
  }
  return checksums;
}

std::string VerifyRunFiles(const std::string& folder,
                           const std::map<std::string, std::string>& recorded) {
  for (const std::string& name : CheckedRunFiles()) {
    const auto it = recorded.find(name);
    if (it == recorded.end()) continue;
    const fs::path path = fs::path(folder) / name;
    std::error_code ec;
    if (!fs::exists(path, ec)) return "missing " + name;
    std::string bytes;
    try {
      bytes = ReadFile(path.string());
    } catch (const FileError& e) {
      return e.what();
    }
    const std::string found = FileChecksum(bytes);
    if (found != it->second) {
      return "corrupt " + name + ": checksum mismatch (manifest.json records " + it->second +
             ", the file has " + found + ")";
    }
  }
  return "";
}

}  // namespace srl::runtime
