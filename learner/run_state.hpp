// What a training run carries from step to step and through a checkpoint: the version and step
// counters, the rollouts consumed, the hindsight cap (and the auto cap's early losses) and the
// learner's shuffling RNG.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "common/config.hpp"
#include "learner/update.hpp"
#include "policy/checkpoint.hpp"

namespace lfh::learner {

struct RunState {
  uint64_t version = 0;
  int64_t step = 0;
  int64_t rollouts = 0;
  double cap = 1e9;
  bool cap_fixed = true;  // false while the auto cap still collects early hindsight losses
  std::vector<double> early_losses;
  double lambda = 1;
  bool lambda_fixed = true;               // false while the auto lambda still collects gradient-norm ratios
  std::vector<double> early_grad_ratios;  // the lambda rule's per-step ratios (gradients or losses)
  std::mt19937_64 rng;
  // Which run this is: drawn at a fresh start, kept through resumes (a checkpoint from before run
  // ids gets a new one, said in the log); every metrics line carries it.
  std::string run_id;

  // A run from its initial checkpoint.
  static RunState fresh(const LearnerConfig& c);
  // A run resumed from a checkpoint's meta (c gives lambda where an older meta has none).
  static RunState restored(const policy::CheckpointMeta& m, const LearnerConfig& c);
  // The meta of a checkpoint of this state.
  policy::CheckpointMeta meta(const policy::Architecture& arch, const std::string& config_hash) const;
  // After an update: the next step and version; the auto cap collects the step's hindsight
  // losses and fixes c at their quantile after auto_cap_steps steps (logged once); the auto
  // lambda likewise with the step's gradient-norm ratio.
  void advance(const UpdateStats& us, const LearnerConfig& c);
};

}  // namespace lfh::learner
