// What lfh-compare reads of a comparison's folder (run_comparison.sh's layout), as plain data:
//   RUN_DIR/SUITE/eval/init.json | init_seedK.json    the initial policy's evaluation (step 0)
//   RUN_DIR/SUITE/METHOD/seedK/eval/step_NNNNNN.json  the frozen evaluations of its checkpoints
//   RUN_DIR/SUITE/METHOD/seedK/metrics.jsonl          per learner step: rollouts, groups kept,
//                                                     what the relabels named, the hindsight ratio
//   RUN_DIR/SUITE/METHOD/seedK/config.yaml            the run's config (its K), read as processes do
//   RUN_DIR/SUITE/eval/retain/init*.json, RUN_DIR/SUITE/METHOD/seedK/eval/retain/step_NNNNNN.json
//                                                     the same on the plan's retention suite
//                                                     (pretrained goals: forgetting), when there
// and the suite's tasks through tasks::load_suite. A file that is there but broken is an error
// naming it; a run without evaluations after step 0 is not a seed yet.
#pragma once

#include <array>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tasks/suite.hpp"
#include "tools/compare_stats.hpp"

namespace lfh::compare {

struct RunData {
  SeedRun run;                                          // evaluations by step (0: the initial policy's)
  SeedRun retain;                                       // the same on the retention suite (empty without one)
  std::map<int, int64_t> rollouts;                      // learner step -> rollouts collected by then
  std::map<int, double> kept;                           // learner step -> share of groups with gradient
  std::vector<std::array<double, 3>> ratio_q;           // the hindsight ratio's q10/q50/q90, per step with hindsight
  std::vector<std::string> relabels;                    // every g' its relabeler named
  std::map<int, std::vector<std::string>> relabels_at;  // the same by learner step
  std::map<int, double> grad_cosine;                    // learner step -> cos(grad original, grad hindsight)
  int unsure = 0, relabeled_rewards = 0;                // hindsight rewards that were "unsure", of all given
};

struct MethodData {
  std::string name;
  std::vector<RunData> runs;  // seeds with at least one evaluation after step 0, by seed
};

struct Comparison {
  std::string run_dir, suite_name;
  tasks::Suite suite;
  tasks::SceneVocabulary scene;  // the suite's scene's names (what a relabel is parsed against)
  std::map<int, Eval> init;      // seed -> the initial policy's evaluation; -1: the one of every seed
  std::set<std::string> states;  // the initial states the evaluations started from (lfh-eval --states)
  std::string retain_suite;      // the retention suite the evaluations name ("" : none)
  std::map<int, Eval> retain_init;
  std::vector<MethodData> methods;
  const MethodData* find(const std::string& m) const;
};

// Throws lfh::Error naming the file for anything unreadable or malformed.
Comparison load_comparison(const std::string& run_dir, const std::string& suite,
                           const std::vector<std::string>& methods);

}  // namespace lfh::compare
