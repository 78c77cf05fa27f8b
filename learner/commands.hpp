// The lfh-learner subcommands besides `train`, behind a torch-free interface: the command line
// (learner/main.cpp) parses options and calls these, so it compiles without torch.
#pragma once

#include <cstdint>
#include <string>

#include "common/config.hpp"

namespace lfh::learner {

// Torch's intra-op threads from LFH_TORCH_THREADS (default 2): the launchers give each learner
// its share of the cores.
void set_torch_threads_from_env();

// Behaviour cloning of the DEMO groups in the recording `demos` into the checkpoint directory
// `out` (default runs/<experiment>/sft). 130 when interrupted (nothing written), else 0.
int sft_command(const Config& config, const std::string& demos, std::string out, uint64_t seed);

// An untrained checkpoint for RL from scratch, its vocabulary from the scene of the groups in
// `scene_recording`, into `out` (default runs/<experiment>/init).
int init_command(const Config& config, const std::string& scene_recording, std::string out, uint64_t seed);

// Every loss term of the TRAIN groups (and their answers) in `batch` under the checkpoint
// `checkpoint`, printed (one JSON object with `json`), without updating.
int loss_command(const Config& config, const std::string& batch, const std::string& checkpoint, bool json);

}  // namespace lfh::learner
