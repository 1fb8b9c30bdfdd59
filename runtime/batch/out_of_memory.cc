#include "runtime/batch/out_of_memory.h"

#include <filesystem>
#include <optional>
#include <sstream>

#include "runtime/core/atomic_file.h"
#include "runtime/report/manifest.h"

namespace srl::runtime::batch {
namespace {

constexpr std::string_view kMarker = " out of memory: ";
// Ends a streak: the stops before it were counted into a failure, and a retry asked for
// (srl batch --retry-failed) starts with a clean count.
constexpr std::string_view kRecordedMarker = " recorded as failed: ";

}  // namespace

int ConsecutiveOutOfMemoryStops(std::string_view log_text) {
  int streak = 0;
  bool last_start_ended_so = true;  // no start yet
  std::istringstream lines{std::string(log_text)};
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("== ", 0) == 0) {
      if (!last_start_ended_so) streak = 0;
      last_start_ended_so = false;
    } else if (line.rfind("-- ", 0) == 0 && line.find(kRecordedMarker) != std::string::npos) {
      streak = 0;
      last_start_ended_so = true;
    } else if (line.rfind("-- ", 0) == 0 && line.find(kMarker) != std::string::npos) {
      if (!last_start_ended_so) ++streak;
      last_start_ended_so = true;
    }
  }
  return last_start_ended_so ? streak : 0;
}

bool RecordOutOfMemoryStop(const std::string& folder, const std::string& message) {
  const std::string log = (std::filesystem::path(folder) / "log.txt").string();
  AppendToFile(log, "-- " + UtcNowIso8601() + std::string(kMarker) + message + "\n");
  std::string text;
  try {
    text = ReadFile(log);
  } catch (const FileError&) {
    return false;
  }
  const int stops = ConsecutiveOutOfMemoryStops(text);
  if (stops < kOutOfMemoryAttempts) return false;
  const std::string manifest_path = (std::filesystem::path(folder) / "manifest.json").string();
  std::string error;
  std::optional<Manifest> manifest;
  try {
    manifest = ParseManifestJson(ReadFile(manifest_path), &error);
  } catch (const FileError&) {
    return false;
  }
  if (!manifest) return false;
  manifest->status = RunStatus::kFailed;
  manifest->failure = RunFailure{
      "memory",
      "out of memory in " + std::to_string(stops) + " attempts in a row, the last: " + message +
          "; not tried again until srl batch --retry-failed",
      manifest->iterations_completed};
  WriteFileAtomically(manifest_path, ManifestJson(*manifest));
  AppendToFile(log, "-- " + UtcNowIso8601() + std::string(kRecordedMarker) +
                        manifest->failure->message + "\n");
  return true;
}

}  // namespace srl::runtime::batch
