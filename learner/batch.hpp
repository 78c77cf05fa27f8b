// One learner step's data: the groups of the step (ordered by group_id) and the relabeler's
// answers, turned into tensors. A row is one (trajectory, control step); it holds up to two
// samples that share its observation: the original one (instruction g, advantage from R) when
// the group has reward variance, and the hindsight one (g', advantage from R~) when the group
// was RELABELED with variance in R~. For PPO (every_group) every group's rows hold an original
// sample, whatever its rewards: the critic, not the group, is the baseline.
#pragma once

#include <torch/types.h>

#include <map>
#include <string>
#include <vector>

#include "common/messages.hpp"
#include "policy/network.hpp"

namespace lfh::learner {

struct GroupUse {
  std::string group_id;
  bool grpo = false;                                      // enters the GRPO term
  bool mixed = false;                                     // its rewards have a spread
  bool hindsight = false;                                 // enters the hindsight term
  HindsightStatus status = HindsightStatus::NotSelected;  // the relabeler's answer (NotSelected: none)
  std::string skipped;  // why a RELABELED group gave no hindsight samples, if it did not
  double mean_reward = 0;
};

struct StepBatch {
  int64_t rows = 0;
  torch::Tensor frames;                            // uint8 [N, H, W, 3]
  torch::Tensor proprio;                           // float [N, 4]
  torch::Tensor actions;                           // float [N, A], the raw sampled actions
  torch::Tensor old_logprob;                       // float [N], pi_old(a | o, g) as the actor recorded it
  torch::Tensor row_group;                         // int64 [N], index into `groups`
  torch::Tensor orig_tokens, orig_adv, orig_mask;  // [N, L] int64, [N] float, [N] bool
  torch::Tensor hind_tokens, hind_adv, hind_mask;
  torch::Tensor reward;                   // float [N], the row's trajectory reward R
  std::vector<int64_t> trajectory_begin;  // first row of each trajectory, then `rows`
  std::vector<GroupUse> groups;           // every group given, in group_id order
  int64_t orig_samples = 0, hind_samples = 0;
  int64_t human_steps = 0;  // rows a person drove: in no term's samples

  int groups_kept() const;  // groups that give gradient through either term
  // The share of the groups whose original rewards have no spread (all alike): what
  // learner.hindsight_fade scales lambda by. 1 for an empty batch.
  double uninformative_share() const;
  // The same batch with every tensor on `device` (learner.device); itself on the CPU.
  StepBatch to(const torch::Device& device) const;
};

// Throws lfh::Error naming the group for a frame that is not raw RGB of the policy's size or a
// step without an action of the policy's dimension. `hindsight` may be empty (GRPO, PPO).
// every_group (PPO): every group gives original samples; their advantages are left at 0 for
// the update to compute from the critic.
StepBatch build_batch(const std::vector<TrajectoryGroup>& groups,
                      const std::map<std::string, HindsightGroup>& hindsight, const policy::Tokenizer& tokenizer,
                      const policy::Architecture& arch, bool every_group = false);

}  // namespace lfh::learner
