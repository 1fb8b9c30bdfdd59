// The claims jobs of a batch: per experiment with claims, `<out>/<experiment>/claims.md` and
// `.csv` from the runs of the variants its claims name; and `<out>/claims.md` and `.csv`
// over every experiment of the batch.
#pragma once

#include <string>
#include <vector>

#include "runtime/batch/freshness.h"
#include "runtime/batch/plan.h"
#include "runtime/report/claims_table.h"

namespace srl::runtime::batch {

/// The rows of an experiment's claims job (claims in file order, each with its `than` in
/// order), from the run folders of its inputs; runs that are not fresh are not paired.
/// @throws std::exception when the curve of a fresh run cannot be read.
std::vector<ClaimRow> ClaimRows(const BatchPlan& plan, const Job& job,
                                const std::vector<JobState>& run_states);

/// The text of a claims job's claims.md: an experiment's claims, one section each, or the
/// claims of all in one table (its claims.csv is ClaimsCsv of the same rows).
std::string ClaimsMarkdown(const BatchPlan& plan, const Job& job,
                           const std::vector<ClaimRow>& rows);

/// Writes a claims job's files (atomically), then its key file with their checksums, so
/// that a file edited by hand makes the job stale (freshness.h, KeyFileText).
/// @throws std::exception when a curve cannot be read or a file cannot be written.
void ExecuteClaims(const BatchPlan& plan, const Job& job, const std::vector<JobState>& run_states,
                   const std::string& key);

}  // namespace srl::runtime::batch
