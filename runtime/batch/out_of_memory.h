// The rule for a run whose worker ran out of memory: the next batch tries it again (memory may
// be free by then), and the second time in a row it is recorded as failed, so that a run too
// large for the machine is not started by every batch for ever. `srl batch --retry-failed`
// tries it again.
#pragma once

#include <string>
#include <string_view>

namespace srl::runtime::batch {

/// Consecutive worker starts, the last ones of the log, that ended out of memory.
inline constexpr int kOutOfMemoryAttempts = 2;

/// The trailing run of worker starts ("== " header lines) in a run's log.txt text that each
/// ended with an out-of-memory line ("-- ... out of memory: ..."), counted from the last
/// "-- ... recorded as failed: ..." line (a retry asked for after a failure starts afresh).
int ConsecutiveOutOfMemoryStops(std::string_view log_text);

/// Appends the out-of-memory stop (`message` names the peak memory) to the run's log; once
/// kOutOfMemoryAttempts starts in a row have ended so, rewrites the run's manifest as failed
/// in stage "memory", appends a "recorded as failed" line to the log and returns true. False
/// (the run stays not done) otherwise, or when the folder has no manifest to record it in.
/// @throws FileError when the log or the manifest cannot be written.
bool RecordOutOfMemoryStop(const std::string& folder, const std::string& message);

}  // namespace srl::runtime::batch
