// lfh-learner train: the actor-learner loop. Each step waits for B TrainingGroups of the current
// policy version (within the configured lag) and, for algorithm lfh, for the relabeler's answer
// to each of them; runs the update; publishes the next PolicyWeights; writes one metrics line;
// checkpoints every N steps and on SIGINT/SIGTERM.
#pragma once

#include <string>

#include "common/config.hpp"

namespace lfh::learner {

struct TrainOptions {
  std::string init;             // SFT checkpoint (ignored when resuming from a checkpoint)
  std::string checkpoint_dir;   // default runs/<experiment>/checkpoints
  std::string metrics;          // default runs/<experiment>/metrics.jsonl
  bool resume = false;
  std::string learner_id = "learner0";
};

// Hash of the learner settings that shape the update (not steps, checkpoint period, timeouts).
std::string config_hash(const LearnerConfig& c);

int train(const Config& config, const TrainOptions& options);

}  // namespace lfh::learner
