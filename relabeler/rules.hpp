// The LfH relabeling rules for one group, independent of transport and threads: selection,
// the anchor, the backend's proposal, the same-instruction skip, scoring under one shared g',
// and the ablation modes. Every random choice comes from hash(seed, group_id), so a replay
// relabels the same way whatever the arrival order.
#pragma once

#include <optional>
#include <string>

#include "common/config.hpp"
#include "common/messages.hpp"
#include "relabeler/backend.hpp"

namespace lfh::relabeler {

struct Rules {
  RelabelMode mode = RelabelMode::Lfh;
  std::string selection = "threshold";  // threshold | all | random
  double eta = 0.8;
  double fraction = 0.5;
  uint64_t seed = 1;
};
Rules rules_from(const RelabelerConfig& c);

// A per-group RNG seed: hash(seed, group_id, purpose).
uint64_t group_seed(uint64_t seed, const std::string& group_id, const char* purpose);

bool selected(const TrajectoryGroup& g, const Rules& r);
// Uniform among the trajectories with reward 0; -1 when there is none.
int choose_anchor(const TrajectoryGroup& g, uint64_t seed);

// The grammar's other wording of the group's instruction (the rephrase-only ablation's g' for
// every backend: the meaning stays exactly that of g).
Proposal grammar_rephrase(const TrajectoryGroup& g);

// The complete answer for one TRAIN group (every field but created_ns and latency_s).
// Why `instruction` is not a sentence of the task grammar about the group's scene (its objects and
// fixtures), or nothing when it is: the one rule for which proposals become relabels and which
// answers `evaluate` counts as valid.
std::optional<std::string> grammar_error(const TrajectoryGroup& g, const std::string& instruction);

HindsightGroup relabel(const TrajectoryGroup& g, Backend& backend, const Rules& r, const std::string& relabeler_id);

// The answer for a group dropped from a full queue or left when the service stops.
HindsightGroup failed_answer(const TrajectoryGroup& g, const Rules& r, const std::string& backend,
                             const std::string& relabeler_id, const std::string& why);

}  // namespace lfh::relabeler
