#include "cli/progress.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include "runtime/report/csv_cells.h"

namespace srl::cli {

int UpdatesRecorded(const std::string& folder) {
  std::ifstream in(std::filesystem::path(folder) / "curve.csv", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return std::max(0, static_cast<int>(runtime::SplitCsvLines(text.str()).size()) - 2);
}

std::string FormatDuration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buffer[32];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof(buffer), "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  } else if (s >= 60) {
    std::snprintf(buffer, sizeof(buffer), "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%lds", s);
  }
  return buffer;
}

void ProgressPrinter::OnStart(const std::string& run, int iterations, int resumed_at) {
  run_started_ = Clock::now();
  first_iteration_ = resumed_at + 1;
  if (mode_ == Mode::kQuiet) return;
  if (resumed_at >= 0 && mode_ == Mode::kLines) {
    err_ << run << ": resuming after iteration " << resumed_at << "\n";
  }
}

void ProgressPrinter::OnIteration(const std::string& run, const runtime::IterationRecord& record,
                                  int iterations) {
  if (mode_ == Mode::kQuiet) return;
  char reward[96];
  std::snprintf(reward, sizeof(reward), "reward %.2f (mean policy %.2f)", record.eval_reward,
                record.eval_mean_policy_reward);
  // The ETA is the updates' pace: iteration 0 (initial roll-outs, no update) is much cheaper
  // than an update, so the clock restarts after it and no ETA is promised before an update.
  if (record.iteration == 0) {
    run_started_ = Clock::now();
    first_iteration_ = 1;
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - run_started_).count();
  const int done = record.iteration - first_iteration_ + 1;
  const int left = iterations - record.iteration;
  const std::string eta = done > 0 ? FormatDuration(elapsed / done * left) : "?";
  std::ostringstream position_text;
  position_text << "[" << run_number_ << "/" << total_runs_ << "] " << run << "  iteration "
                << record.iteration << "/" << iterations;
  const std::string position = position_text.str();
  if (mode_ == Mode::kTerminal) {
    err_ << "\r\033[K" << position << "  " << reward << "  ETA " << eta << std::flush;
    line_open_ = true;
  } else {
    err_ << position << "  " << reward;
    if (record.iteration > 0) {
      char detail[96];
      std::snprintf(detail, sizeof(detail), "  kl %.3f  eta %.3g  ess %.0f", record.kl,
                    record.eta, record.ess);
      err_ << detail;
    }
    err_ << "\n";
  }
}

void ProgressPrinter::OnNotResumed(const std::string& run, const std::string& reason) {
  if (line_open_) err_ << "\r\033[K";
  line_open_ = false;
  err_ << "srl run: warning: " << run << ": not resumed from " << reason
       << "; starting from the beginning\n";
}

void ProgressPrinter::EndRun() {
  if (line_open_) err_ << "\n";
  line_open_ = false;
}

}  // namespace srl::cli
