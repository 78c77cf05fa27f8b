// The `franka` robot: a Franka Research 3 through libfranka (FCI). Built only where CMake finds
// libfranka (find_package(Franka); docs/LAB.md); without it make_franka_robot says so.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "actor/robot/robot.hpp"

namespace lfh::robot {

struct FrankaOptions {
  std::string host = "172.16.0.2";  // the robot's FCI address
  double control_hz = 10;           // policy commands per second (the 1 kHz loop interpolates)
  // Where the policy frame's origin (table centre) is in the robot's base frame, m.
  std::array<double, 3> base_to_table = {0.45, 0.0, 0.0};
  std::array<double, 7> home = {0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398};  // rad
  double gripper_speed = 0.1;                                                        // m/s
  double grasp_force = 20;                                                           // N
  double gripper_open = 0.08;                                                        // m
  double max_speed = 0.25;  // m/s: the 1 kHz loop never moves the grip point faster
  // Cartesian impedance: stiff enough to follow, soft enough to yield to a person or an obstacle.
  double translational_stiffness = 1500;  // N/m
  double rotational_stiffness = 150;      // Nm/rad
};

// True when this build has the franka backend.
bool have_franka();
// Connects to the robot (throws lfh::Error naming the host and libfranka's message), or, in a
// build without libfranka, throws lfh::Error saying what is missing and how to build with it.
std::unique_ptr<Robot> make_franka_robot(const FrankaOptions& o);

}  // namespace lfh::robot
