// lfh-learner train: the actor-learner loop. Each step waits for B TrainingGroups of the current
// policy version (within the configured lag) and, for algorithm lfh, for the relabeler's answer
// to each of them; runs the update; publishes the next PolicyWeights; writes one metrics line;
// checkpoints every N steps and on SIGINT/SIGTERM.
#pragma once

#include <string>

#include "common/config.hpp"

namespace lfh::learner {

struct TrainOptions {
  std::string init;            // SFT checkpoint (ignored when resuming from a checkpoint)
  std::string checkpoint_dir;  // default runs/<experiment>/checkpoints
  std::string metrics;         // default runs/<experiment>/metrics.jsonl
  bool resume = false;
  // A fresh start (no --resume) into paths that already hold a run is refused; force_new moves
  // that run aside (each of its files and folders to <path>.previous-<UTC time>) first.
  bool force_new = false;
  std::string learner_id = "learner0";
  // Frozen-policy evaluation through EVAL actors (`lfh-actor --eval --eval-every M`, mean
  // action): every version divisible by eval_every is written to eval_metrics once
  // eval_episodes of its EVAL trajectories have arrived; they never enter a training batch.
  // eval_every 0: EVAL groups are ignored; otherwise eval_episodes must be > 0 (lfh-learner checks).
  int eval_every = 0;
  int eval_episodes = 0;
  std::string eval_metrics;     // default: eval.jsonl beside the metrics
  double eval_timeout_s = 300;  // after the last step, how long to wait for its evaluation
};

// Hash of the settings that shape the update: every learner setting but the few that do not
// (steps, checkpoint period and retention, timeouts, device, SFT's) and the relabel mode its
// hindsight answers are made in. A resume under another hash is refused.
std::string config_hash(const Config& c);
// The hash of builds before that (a hand-kept list), accepted at resume for their runs.
std::string legacy_config_hash(const Config& c);

int train(const Config& config, const TrainOptions& options);

}  // namespace lfh::learner
