// lfh-bench: each mode measures one part of lfh and, in the same run, a baseline for it, and
// prints both and their ratio.
#pragma once

#include <CLI/CLI.hpp>

#include <chrono>

namespace lfh::bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// `transport`: TrajectoryGroup throughput and latency between two processes, against ddsperf.
void add_transport(CLI::App& app);
// `actor`: env steps/s through the rollout path against bare simulation + render; `experts`:
// the scripted experts' full sweep over the suites.
void add_actor(CLI::App& app);
// `learner`: samples/s of a full update against a plain libtorch loop on the same model and data.
void add_learner(CLI::App& app);
// `relabeler`: relabeling queries/s through the service and lfh-vlm-stub against the bound C/L.
void add_relabeler(CLI::App& app);
// `intake`: TrajectoryGroups/s into one learner's Inbox from N writer processes, vs a bare reader.
void add_intake(CLI::App& app);
// `pipeline`: learner steps/min of learner + N actors on demand, lag 0 against lag 1.
void add_pipeline(CLI::App& app);
// `transfer`: how far behaviour cloning on one goal carries to the goals that share parts with it.
void add_transfer(CLI::App& app);

}  // namespace lfh::bench
