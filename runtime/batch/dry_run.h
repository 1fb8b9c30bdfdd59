// `srl batch --dry-run`: what a batch would do and roughly how long its runs take.
#pragma once

#include <string>

#include "lang/graph_spec.h"
#include "runtime/batch/plan.h"
#include "runtime/batch/runner.h"

namespace srl::runtime::batch {

/// The expected length of a roll-out: max_steps, cut short by the world's reset probability
/// p (a geometric length: (1 - (1 - p)^max_steps) / p).
double ExpectedRolloutSteps(const lang::RunSpec& run);

/// Environment steps a run simulates: every roll-out collected for learning (initial ones,
/// then `rollouts` per update) and the evaluation after each iteration (stochastic and mean
/// policy, `evaluate.rollouts` each), at the expected roll-out length.
double SimulatedSteps(const lang::RunSpec& run);

/// The estimated cost of a run in seconds of one core (docs/batch.md, "Cost model"):
/// simulated steps x a per-step cost that grows with the rendered image size, plus per
/// update a learner cost that grows with the cube of the samples in the data window and an
/// encoder cost proportional to epochs x samples x input size x hidden width.
double EstimatedSeconds(const lang::RunSpec& run);

/// One line per job, `<kind> <name>  <state>[ (<reason>)]  [~cost]`, marking the jobs that
/// would execute with `*`, then a totals line. A run's cost is the median wall time of the
/// completed runs of its configuration (other seeds) recorded in their manifests, "(median
/// of N recorded runs)", or else EstimatedSeconds. Deterministic (no times of day).
std::string DryRunText(const BatchPlan& plan, const BatchOptions& options);

}  // namespace srl::runtime::batch
