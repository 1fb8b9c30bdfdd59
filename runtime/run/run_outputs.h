// The files of a completed run folder that tables and figures read, and their checksums: a
// run records them in its manifest when it completes, and `srl batch` checks them before it
// trusts the folder, so that a truncated or altered file is computed again, never tabulated.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace srl::runtime {

/// curve.csv, final_policy.csv and latent.csv: the run's records that the batch reads.
const std::vector<std::string>& CheckedRunFiles();

/// FNV-1a 64 of `bytes`, as 16 hex digits.
std::string FileChecksum(std::string_view bytes);

/// The checksum of each file of CheckedRunFiles that `folder` holds.
/// @throws FileError when one cannot be read.
std::map<std::string, std::string> ChecksumRunFiles(const std::string& folder);

/// "" when every file of CheckedRunFiles that `recorded` (a manifest's checksums) names is in
/// `folder` with that checksum; else why not, e.g. "corrupt curve.csv: checksum mismatch
/// (manifest.json records 0123456789abcdef, the file has fedcba9876543210)" or
/// "missing latent.csv". Other names in `recorded` are ignored.
std::string VerifyRunFiles(const std::string& folder,
                           const std::map<std::string, std::string>& recorded);

}  // namespace srl::runtime
