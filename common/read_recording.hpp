// Reading recorded topics back as lfh's C++ types, for the tools that work on recordings
// (SFT on demonstrations, `lfh-learner loss`, `lfh-relabeler evaluate`).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/messages.hpp"

namespace lfh {

struct Recorded {
  std::vector<TrajectoryGroup> groups;
  std::vector<HindsightGroup> hindsight;
  std::vector<PolicyWeights> weights;
  uint64_t skipped = 0;                // other topics, other schema versions, other experiments
  std::optional<std::string> problem;  // a cut or corrupt file: everything before it was read
};

struct ReadFilter {
  std::string experiment;         // "" : any
  std::optional<GroupKind> kind;  // for TrajectoryGroups
  bool groups = true, hindsight = true, weights = false;
};

// Throws lfh::Error when the file cannot be opened or is not MCAP, or when every lfh message in
// it is of another schema version (naming both versions); a file cut or corrupted after its
// start is returned with `problem` set and every message before the damage.
Recorded read_recording(const std::string& path, const ReadFilter& filter = {});

}  // namespace lfh
