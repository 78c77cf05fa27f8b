// The stages of an experiment around its training runs, each done once and kept (running a
// plan again redoes nothing that exists): the shared initial policy (scripted demonstrations
// and behaviour cloning, or an untrained network per seed), frozen-policy evaluations of the
// initial policy and of every checkpoint, and each suite's report by lfh-compare.
#pragma once

#include <string>
#include <vector>

#include "runner/child.hpp"
#include "runner/context.hpp"

namespace lfh::runner {

// The initial checkpoint of `seed`'s runs: the plan's checkpoint, RUN_DIR/sft (made once from
// RUN_DIR/demos.mcap, recorded first, and evaluated on the demonstrations' suite), or
// RUN_DIR/init_seedN (an untrained network in the scene of the first suite).
std::string prepare_init(const Context& ctx, int seed);

// lfh-eval (mean action) of `checkpoint` on `suite` into `out` unless `out` is already an
// evaluation on that suite (one on another suite is an error, never reused); written whole or
// not at all. `episodes` per task (0: the plan's eval_episodes). Throws lfh::Error with the end
// of `log`, Interrupted.
void evaluate(const Context& ctx, const std::string& checkpoint, const std::string& suite, const std::string& out,
              const std::string& log, const std::vector<std::string>& extra = {}, int episodes = 0);

// The initial policy on `suite`: SUITE/eval/init.json (init_seedN.json from scratch), and on the
// plan's retention suite: SUITE/eval/retain/init.json.
void evaluate_init(const Context& ctx, const std::string& suite, int seed);
// Every checkpoint of a run that has no evaluation yet: SUITE/METHOD/seedN/eval/step_NNNNNN.json,
// and on the retention suite SUITE/METHOD/seedN/eval/retain/step_NNNNNN.json.
void evaluate_checkpoints(const Context& ctx, const Cell& cell);

// RUN_DIR/SUITE/summary.md and its plots, every figure lfh-compare's; its table to the terminal.
void report(const Context& ctx, const std::string& suite);

// Waits for `child` to end, stopping it on SIGINT/SIGTERM (then throws Interrupted); its code.
int run_to_end(Child& child, double stop_s);

}  // namespace lfh::runner
