// One training run of a plan, supervised: its relabeler (a method that trains on hindsight),
// its actor and its learner as separate processes in the run's DDS partition, a terminal line
// per learner step, liveness from exit codes and heartbeats (a process silent past the plan's
// stale_s is hung or stopped), restarts with back-off when the plan asks for them (a learner
// resumes from its newest checkpoint), and a clean stop — the learner first, so that it
// checkpoints while the others still run.
#pragma once

#include <string>

#include "runner/context.hpp"

namespace lfh::runner {

// Trains `cell` from `init` into RUN_DIR/SUITE/METHOD/seedN until its learner.steps, resuming
// what is there; returns at once for a run that has its steps. Throws lfh::Error naming the
// process that failed (its log's last lines included), Interrupted on SIGINT/SIGTERM.
void train_run(const Context& ctx, const Cell& cell, const std::string& init);

// Lines in a metrics JSONL: the learner steps a run has done (0 without the file).
int steps_done(const std::string& metrics);

}  // namespace lfh::runner
