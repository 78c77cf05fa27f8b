#include "tasks/privileged.hpp"

#include "common/error.hpp"

namespace lfh::tasks {

WorldState world_from(const PrivilegedState& p, const std::vector<std::string>& objects,
                      const std::vector<std::string>& fixtures, const std::string& where) {
  if (p.object_pose.size() != 7 * objects.size())
    throw Error(where + ": privileged state has " + std::to_string(p.object_pose.size()) + " pose values for " +
                std::to_string(objects.size()) + " objects (7 each)");
  if (p.touching.size() != objects.size())
    throw Error(where + ": privileged state has " + std::to_string(p.touching.size()) + " contact flags for " +
                std::to_string(objects.size()) + " objects");
  if (p.fixture_qpos.size() != fixtures.size())
    throw Error(where + ": privileged state has " + std::to_string(p.fixture_qpos.size()) + " fixture positions for " +
                std::to_string(fixtures.size()) + " fixtures");
  WorldState w;
  for (size_t i = 0; i < objects.size(); ++i) {
    w.objects[objects[i]] = {p.object_pose[7 * i], p.object_pose[7 * i + 1], p.object_pose[7 * i + 2]};
    if (p.touching[i]) w.touching.insert(objects[i]);
  }
  for (size_t i = 0; i < fixtures.size(); ++i) w.fixtures[fixtures[i]] = p.fixture_qpos[i];
  return w;
}

}  // namespace lfh::tasks
