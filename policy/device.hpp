// Where a network runs: a device setting (learner.device for training and SFT, actor.device for
// the actors' and lfh-eval's inference) as a torch device.
#pragma once

#include <torch/types.h>

#include <string>

namespace lfh::policy {

// "cpu", "cuda" or "cuda:N" (config.cpp has checked the form) as a torch device. Throws
// lfh::Error naming `setting` when CUDA is asked for and this LibTorch or this host has none,
// so a process stops at start instead of at its first tensor.
torch::Device device_for(const std::string& setting, const std::string& value);

}  // namespace lfh::policy
