// `lfh-relabeler evaluate`: a backend measured against privileged-state truth on recorded sim
// groups, before anyone spends robot time on it. For each group with a failed trajectory the
// anchor is chosen as the service chooses it; the truth is the noiseless oracle.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "common/messages.hpp"
#include "relabeler/backend.hpp"

namespace lfh::relabeler {

struct EvalReport {
  int groups = 0;  // groups with an anchor
  int failed = 0;  // backend failures (no answer)
  // "nothing": positive = the backend says nothing happened.
  int nothing_tp = 0, nothing_fp = 0, nothing_fn = 0, nothing_tn = 0;
  int instructions = 0, valid_instructions = 0, true_instructions = 0;  // true: the anchor achieved it
  // rewards[backend: 0 no, 1 unsure, 2 yes][truth: 0 no, 1 yes]
  int confusion[3][2] = {{0, 0}, {0, 0}, {0, 0}};
};

EvalReport evaluate(const std::vector<TrajectoryGroup>& groups, Backend& backend, Backend& truth, uint64_t seed);
nlohmann::ordered_json to_json(const EvalReport& r);
std::string to_text(const EvalReport& r);

}  // namespace lfh::relabeler
