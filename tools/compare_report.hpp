// A comparison's summary.md and plots: every figure of it computed here, each with one
// definition, stated once at the top of the summary (compare_stats.hpp holds the arithmetic).
#pragma once

#include <string>
#include <vector>

#include "tools/compare_load.hpp"

namespace lfh::compare {

struct ReportOptions {
  std::vector<std::string> methods;
  std::string headline;  // the method the headline is about ("" : the first lfh* method, else the second)
  int last = 3;          // evaluations averaged into a run's final success
  int resamples = 2000;  // bootstrap resamples
  bool redraw = true;    // each resample also redraws every evaluation's per-task successes
};

// A method's reference: GRPO with the method's dual-clip and noise options (grpo-dual3-std0.5
// for lfh-dual3-std0.5: like for like) when that method has runs here, else plain grpo; a GRPO
// method is its own.
std::string reference_for(const std::string& method, const Comparison& c);
// The method the headline is about.
std::string headline_method(const ReportOptions& o);

// The whole summary.md.
std::string summary(const Comparison& c, const ReportOptions& o);
// success.png (frozen success against rollouts, seed mean with min-max bars), success_se.png
// (against the learner step, mean ± SE) and groups_kept.png, into RUN_DIR/SUITE/.
void plots(const Comparison& c, const ReportOptions& o);

}  // namespace lfh::compare
