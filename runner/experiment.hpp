// A whole plan: the shared initial policy, then its runs in lanes (that many side by side, each
// lane taking the next run or evaluation when it is free), every checkpoint evaluated, and the
// reports. What exists is kept: a finished run is skipped, an interrupted one resumes, an
// evaluation is not redone, so running the plan again continues it.
#pragma once

#include <optional>

#include "runner/context.hpp"

namespace lfh::runner {

struct RunOptions {
  std::optional<size_t> cell;  // only this run (a Slurm array task): no initial evaluation, no report
  bool report = true;
};

// 0 when every run and report is done, 1 when one failed (the others went on; starting the plan
// again resumes it), 130 when interrupted.
int run_experiment(Context& ctx, const RunOptions& o);

}  // namespace lfh::runner
