// The iteration loop of one run (docs/algorithms.md 6): initial roll-outs, then per iteration
// encoder refit, NP-REPS update, evaluation on fixed seeds, new roll-outs; a record and a
// checkpoint after every iteration, so that a killed run resumes where it stopped.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lang/graph_spec.h"
#include "runtime/report/iteration_record.h"
#include "runtime/report/manifest.h"
#include "runtime/run/run_setup.h"

namespace srl::runtime {

/// Told about progress; called on the run's thread.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void OnStart(const std::string& run, int iterations, int resumed_at) {}
  virtual void OnIteration(const std::string& run, const IterationRecord& record,
                           int iterations) {}
  /// The run's checkpoint or the encoder weights it names could not be used (damaged, or of
  /// another configuration): `reason` names the file; the run starts from the beginning.
  virtual void OnNotResumed(const std::string& run, const std::string& reason) {}
};

struct RunOptions {
  std::string folder;  // the run's output folder (curve.csv, manifest.json, ...)
  bool resume = true;  // continue from checkpoint.bin when it matches the configuration
  std::string experiment_file;
  /// Also write each update's data window as window-<iteration>.csv (window_file.h).
  bool save_windows = false;
};

struct RunOutcome {
  RunStatus status = RunStatus::kRunning;
  std::optional<RunFailure> failure;
  std::vector<IterationRecord> records;
  int resumed_at = -1;  // the iteration the run resumed after, -1 when it started fresh
};

/// The manifest of `run` as it starts: what runs (names, configuration and its hash, seed,
/// iterations planned), with what (build, algorithm version, host) and since when. The one
/// place a run's manifest is filled in; ExecuteRun adds the libraries it loaded.
Manifest StartingManifest(const lang::RunSpec& run, const RunOptions& options);

/// Writes the manifest of a run that could not be set up (StartingManifest, failed with
/// `failure`, no libraries): `srl batch` then records the failure instead of retrying the run
/// every time.
void WriteSetupFailure(const lang::RunSpec& run, const RunOptions& options,
                       const RunFailure& failure);

/// Runs `run` to the end, writing its folder as it goes. Numerical faults (NumericalError:
/// solver failure, NaN) end the run as failed, recorded in manifest.json with stage and
/// iteration; they are not rethrown. A damaged checkpoint or weight file is not trusted: the
/// run starts afresh (RunObserver::OnNotResumed says why). A completed run's manifest
/// records the checksums of its records (runtime/run/run_outputs.h).
/// The run holds its folder's RunFolderLock throughout.
/// @throws std::invalid_argument when the run cannot be set up (see BuildRunSetup);
///         FileError (a std::system_error) when the folder cannot be written or read; a
///         std::system_error when another process is running in the folder.
RunOutcome ExecuteRun(const lang::RunSpec& run, const RunOptions& options,
                      RunObserver& observer);

}  // namespace srl::runtime
