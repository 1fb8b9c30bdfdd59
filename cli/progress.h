// Progress of `srl run` on standard error: one rewritten line on a terminal, plain lines
// otherwise, nothing but failures with --quiet.
#pragma once

#include <chrono>
#include <iosfwd>
#include <string>

#include "runtime/run/run_loop.h"

namespace srl::cli {

class ProgressPrinter : public runtime::RunObserver {
 public:
  enum class Mode { kTerminal, kLines, kQuiet };
  ProgressPrinter(std::ostream& err, Mode mode, int total_runs)
      : err_(err), mode_(mode), total_runs_(total_runs) {}

  /// Before each run: its position among all runs (from 1).
  void BeginRun(int run_number) { run_number_ = run_number; }
  void EndRun();

  void OnStart(const std::string& run, int iterations, int resumed_at) override;
  void OnIteration(const std::string& run, const runtime::IterationRecord& record,
                   int iterations) override;
  /// Always printed, even with --quiet: a damaged file is news.
  void OnNotResumed(const std::string& run, const std::string& reason) override;

 private:
  using Clock = std::chrono::steady_clock;
  std::ostream& err_;
  Mode mode_;
  int total_runs_;
  int run_number_ = 0;
  int first_iteration_ = 0;
  Clock::time_point run_started_;
  bool line_open_ = false;
};

/// "1h02m", "3m05s", "12s".
std::string FormatDuration(double seconds);

/// Updates (iterations >= 1) in the curve.csv of the run folder `folder` so far: its records
/// after the header and iteration 0; 0 when there is none yet.
int UpdatesRecorded(const std::string& folder);

}  // namespace srl::cli
