// Recorded steps to the tensors the learner trains on, for the RL batch and SFT alike: one row
// per (trajectory, control step) with the policy frame, proprioception, the raw recorded action
// and its behaviour log-prob.
#pragma once

#include <torch/types.h>

#include <cstdint>
#include <string>

#include "common/messages.hpp"
#include "policy/network.hpp"

namespace lfh::learner {

struct StepTensors {
  torch::Tensor frames;   // uint8 [N, H, W, 3], top row first
  torch::Tensor proprio;  // float [N, proprio_dim]
  torch::Tensor actions;  // float [N, action_dim], as recorded (the raw sample)
  torch::Tensor logprob;  // float [N], pi_old(a | o, g) as the actor recorded it

  static StepTensors allocate(int64_t rows, const policy::Architecture& arch);
  // Copies `s` into row `row`. Throws lfh::Error, prefixed with `where`, for a frame that is not
  // raw RGB of the policy's size or an action or proprio of another dimension.
  void put(int64_t row, const Step& s, const policy::Architecture& arch, const std::string& where);
};

// The checks put() makes, for one step and for every step of a group (the error names the
// group, trajectory and step): for callers that vet data before they keep it.
void check_step(const Step& s, const policy::Architecture& arch, const std::string& where);
void check_group(const TrajectoryGroup& g, const policy::Architecture& arch);
// How put() and check_group() name a step in their errors.
std::string step_where(const TrajectoryGroup& g, size_t trajectory, size_t step);

}  // namespace lfh::learner
