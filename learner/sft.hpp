// Behaviour cloning on scripted demonstrations: the policy's mean regresses the expert's
// actions (clipped to the action range) given frame, instruction and proprio. The log-std is
// not trained here: it is a floored part of the architecture, so SFT cannot collapse the
// exploration that GRPO and hindsight need.
#pragma once

#include <torch/torch.h>

#include <functional>
#include <random>
#include <vector>

#include "common/config.hpp"
#include "common/messages.hpp"
#include "policy/network.hpp"

namespace lfh::learner {

// The architecture for a scene: the configured shape plus the grammar's vocabulary of the
// scene's objects and fixtures.
policy::Architecture architecture_for(const PolicyConfig& config, const std::vector<std::string>& objects,
                                      const std::vector<std::string>& fixtures);

struct SftProgress {
  int epoch = 0, epochs = 0;
  double train_loss = 0, val_loss = 0;
  double seconds = 0;
};

struct SftResult {
  int64_t train_samples = 0, val_samples = 0;
  int64_t failed_trajectories = 0;  // unsuccessful expert episodes, not cloned
  std::vector<SftProgress> epochs;  // one per epoch
  bool interrupted = false;         // SIGINT/SIGTERM: stopped after the last epoch in `epochs`
};

// The network trains on the device it is on (lfh-learner sft moves it to learner.device and
// back). Groups are split into train/validation by hash of group_id (val_fraction), independent of
// their order in the file; trajectories the expert did not succeed in are left out. A shutdown
// request (SIGINT/SIGTERM) stops it at the end of the current batch (`interrupted`). Throws
// lfh::Error naming the group for a step the policy cannot take, or when none succeeded.
SftResult run_sft(policy::PolicyNet& net, const std::vector<TrajectoryGroup>& demos, const SftConfig& config,
                  uint64_t seed, const std::function<void(const SftProgress&)>& progress = {});

// A frame [H, W, C] moved so that output pixel (y, x) is input pixel (y + dy, x + dx), edges
// repeated.
torch::Tensor shift_frame(const torch::Tensor& frame, int dy, int dx);

// SFT's augmentation: each frame of [N, H, W, C] shifted by its own dy, dx drawn from [-pad, pad].
// The demonstrations' camera never moves, so without it the CNN can fit the pixel positions of a
// few hundred scenes; shifted, it has to read where the cube is relative to the gripper, which
// is what carries over to the states a cloned policy drifts into.
torch::Tensor random_shift(const torch::Tensor& frames, int pad, std::mt19937_64& rng);

// Mean squared error of the policy mean against the clipped actions over the given groups'
// successful trajectories (the ones SFT clones).
double bc_loss(policy::PolicyNet& net, const std::vector<TrajectoryGroup>& demos);

}  // namespace lfh::learner
