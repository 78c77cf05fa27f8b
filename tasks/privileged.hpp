// The world state a predicate judges, read back from a recorded PrivilegedState (the sim's
// per-step record in a TrajectoryGroup): what lets the oracle relabeler and offline tools judge
// goals on recorded rollouts exactly as the env judged them live.
#pragma once

#include <string>
#include <vector>

#include "common/messages.hpp"
#include "tasks/predicates.hpp"

namespace lfh::tasks {

// object_pose holds 7 floats (x, y, z, quaternion) per object in `objects` order, touching one
// flag per object, fixture_qpos one value per fixture. Throws lfh::Error naming `where` and the
// field when the sizes do not fit the names.
WorldState world_from(const PrivilegedState& p, const std::vector<std::string>& objects,
                      const std::vector<std::string>& fixtures, const std::string& where);

}  // namespace lfh::tasks
