// Test support: deterministic samples of every topic type.
#pragma once

#include <cstdint>
#include <string>

#include "common/messages.hpp"

namespace lfh::test {

// A group of `k` trajectories of `steps` steps each; every frame holds `frame_bytes` bytes.
// All content is derived from `seed`, so two calls with the same arguments are equal.
TrajectoryGroup make_group(uint64_t seed, int k = 2, int steps = 3, size_t frame_bytes = 64 * 64 * 3);
// A group whose serialized size is about `bytes` (one trajectory, one big frame).
TrajectoryGroup make_group_of_size(uint64_t seed, size_t bytes);
HindsightGroup make_hindsight(uint64_t seed);
PolicyWeights make_weights(uint64_t version, size_t bytes = 4096);
Status make_status(uint64_t seq);

}  // namespace lfh::test
