// The arm a lab actor drives: its state, one end-effector command per control period, stop and
// reset. Backends: `sim` (the MuJoCo tabletop, paced to the wall clock, sim_robot.hpp) and
// `franka` (libfranka, franka_robot.hpp, built only where CMake finds libfranka).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace lfh::robot {

// What the actor reads before every decision, in the policy's frame (the tabletop's: metres,
// table centre at the origin, z up).
struct RobotState {
  std::array<double, 3> ee_position{};  // grip point
  double gripper_width = 0;             // m between the fingers
  std::vector<double> joints;           // joint positions, rad
  bool moving_allowed = true;           // false after stop() until the next reset()
};

// One control period's motion: a translation of the grip point (already scaled to metres and
// checked by robot::Safety) and the gripper's state.
struct Command {
  std::array<double, 3> delta{};
  bool close_gripper = false;
};

struct JointLimits {
  std::vector<double> lower, upper;  // rad, one per joint
};

class Robot {
 public:
  virtual ~Robot() = default;
  virtual std::string name() const = 0;
  virtual double control_hz() const = 0;
  virtual JointLimits joint_limits() const = 0;
  virtual RobotState state() = 0;
  // Executes one control period and returns when it is over (the pacing is the backend's).
  // Returns "" or why the arm could not follow (a reflex, a lost connection): the episode's
  // termination.
  virtual std::string command(const Command& c) = 0;
  // Halts motion at once; safe from any thread (the watchdog, the emergency stop). The arm
  // stays halted until reset().
  virtual void stop() = 0;
  // Brings the arm (and, in simulation, the scene) to the start of the next episode; recovers
  // from a reflex first. Throws lfh::Error naming what failed.
  virtual void reset() = 0;
};

}  // namespace lfh::robot
