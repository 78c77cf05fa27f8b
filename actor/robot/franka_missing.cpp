// The franka backend in a build without libfranka: refuses at start, saying what is missing.
#include "actor/robot/franka_robot.hpp"

#include "common/error.hpp"

namespace lfh::robot {

bool have_franka() { return false; }

std::unique_ptr<Robot> make_franka_robot(const FrankaOptions& o) {
  throw Error("robot.backend franka (host " + o.host +
              "): this build of lfh has no libfranka. Build libfranka (0.13.x, for the FR3), then configure lfh "
              "with -DFranka_DIR=<libfranka's build folder> and rebuild (docs/LAB.md)");
}

}  // namespace lfh::robot
