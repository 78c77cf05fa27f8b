// Learner checkpoints: one directory per step under <dir>/step_NNNNNN/ holding meta.json
// (version, step, architecture, config hash, RNG state, counters), policy.lfhw (the parameter
// codec's bytes), optimizer.pt (torch's archive of the optimizer state) and, for PPO, value.lfhw
// (its value head, in the same codec). Written into a
// temporary directory and renamed, so a crash never leaves a half checkpoint as the newest.
#pragma once

#include <torch/optim/optimizer.h>

#include <optional>
#include <string>
#include <vector>

#include "policy/network.hpp"

namespace lfh::policy {

struct CheckpointMeta {
  uint64_t version = 0;      // policy version of the saved weights
  int64_t step = 0;          // learner steps done
  std::string architecture;  // Architecture JSON
  std::string config_hash;   // of the learner settings that shape the update ("" : SFT)
  std::string rng_state;     // the learner's std::mt19937_64
  int64_t rollouts = 0;      // trajectories consumed so far
  double cap = 0;            // the hindsight cap in force
  bool cap_fixed = true;     // false while auto_cap is still collecting
  std::vector<double> early_hindsight_losses;
  double lambda = -1;        // the hindsight lambda in force (< 0: the config's; older checkpoints)
  bool lambda_fixed = true;  // false while auto_lambda is still collecting
  std::vector<double> early_grad_ratios;
  std::string kind = "rl";  // "sft", "init" (untrained, lfh-learner init) or "rl"
  std::string run_id;       // the training run's (drawn at its start, kept through resumes); "" : older
};

// Returns the checkpoint's directory. `value_head` may be null (every algorithm but PPO).
std::string save_checkpoint(const std::string& dir, const CheckpointMeta& meta, PolicyNet& net,
                            torch::optim::Optimizer* optimizer, const torch::nn::Module* value_head = nullptr);

// The newest step_* directory under `dir` that has a meta.json, if any.
std::optional<std::string> newest_checkpoint(const std::string& dir);

// A checkpoint path: a step directory, or a checkpoints directory (its newest step).
std::string resolve_checkpoint(const std::string& path);

CheckpointMeta read_checkpoint_meta(const std::string& path);

// Loads into `net` (which must have the checkpoint's architecture) and, if given, the
// optimizer and the value head. Throws lfh::Error naming the checkpoint for another
// architecture, for another config when `config_hash` is non-empty, and for a value head asked
// of a checkpoint without one.
CheckpointMeta load_checkpoint(const std::string& path, PolicyNet& net, torch::optim::Optimizer* optimizer,
                               const std::string& config_hash = "", torch::nn::Module* value_head = nullptr);

// A network built from the checkpoint's own architecture, with its weights.
PolicyNet load_policy(const std::string& path, CheckpointMeta* meta = nullptr);

}  // namespace lfh::policy
