// The policy network's shape as data, without torch: what the actor, the learner's intake and
// the tools compare and check groups against (network.hpp builds the network from it).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lfh::policy {

// Everything that fixes the network's shape and its inputs' meaning. Its hash is what actor and
// learner compare: learning rates and other training settings are not part of it.
struct Architecture {
  int image_size = 64;                            // square RGB frames
  std::vector<int> stem_channels = {16, 32, 32};  // 4x4 stride-2 convolutions
  int film_blocks = 2;                            // 3x3 conv + FiLM + ReLU, residual
  int word_dim = 32;
  int lang_dim = 64;
  int hidden = 128;
  int max_words = 12;
  std::string encoder = "gru";  // "gru" (ordered) or "bag" (order-blind, legacy)
  int proprio_dim = 4;          // grip x, y, z (m); gripper opening (m)
  int action_dim = 4;           // dx, dy, dz, gripper in [-1, 1]
  double log_std = -1.2;        // exploration noise, per action component
  double log_std_min = -3.0;    // floor, also when log_std is learned
  bool learn_log_std = false;
  std::vector<std::string> vocabulary;  // sorted words; token 0 pads, 1 is unknown

  std::string to_json() const;
  static Architecture from_json(const std::string& text);  // throws lfh::Error naming the field
  std::string hash() const;                                // hex FNV-1a of to_json()
  int64_t features_dim() const;                            // stem output, flattened
  void validate() const;                                   // throws lfh::Error naming the bad field
};

}  // namespace lfh::policy
