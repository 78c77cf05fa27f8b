// The arm a lab actor drives: its state, one end-effector command per control period, and the
// motions a person asks for. Backends: `sim` (the MuJoCo tabletop, paced to the wall clock,
// sim_robot.hpp) and `franka` (libfranka, franka_robot.hpp, built only where CMake finds
// libfranka).
//
// Motion is the person's to allow. A backend moves the arm only
//   - in command(), between begin_episode() (after the person's Reset done) and the episode's end,
//   - in home(), which the person asked for with its own confirmation ("Move home"),
// and stop() (any thread: the emergency stop, the watchdog) ends either at once and leaves the
// arm held until the person's next begin_episode() or home(). Nothing else moves it: ending an
// episode, a reward, a fault and recover() leave it where it is.
#pragma once

#include <array>
#include <functional>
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
  bool moving_allowed = true;           // false after stop() until begin_episode() or home()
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

  // Starts an episode from where the arm is, moving nothing by itself: lifts a stop(), starts
  // the controller at the current pose (and, in simulation, sets up the arranged scene).
  // Returns "" or why it cannot start (a fault to recover first, the arm away from home).
  virtual std::string begin_episode() = 0;
  // Executes one control period and returns when it is over (the pacing is the backend's).
  // Returns "" or why the arm could not follow (halted, a reflex, a lost connection): the
  // episode's termination.
  virtual std::string command(const Command& c) = 0;
  // The episode is over: the arm holds where it is until the person's next action.
  virtual void hold() = 0;
  // Halts motion at once; safe from any thread (the watchdog, the emergency stop).
  virtual void stop() = 0;

  // Why the arm cannot move ("" when it can): a reflex or a lost connection that recover()
  // must clear first.
  virtual std::string fault() = 0;
  // Clears a fault without moving the arm (the FR3: libfranka's automaticErrorRecovery).
  // Returns "" or why it failed.
  virtual std::string recover() = 0;
  // Drives the arm to its home pose in joint space; `tick` is called once per control period
  // (the caller's watchdog). Returns "" on arrival, or why it stopped short (stop(), a reflex):
  // the arm is then held where it stopped.
  virtual std::string home(const std::function<void()>& tick) = 0;
  // Whether the arm is at its home pose (within a few mrad per joint), where episodes start.
  virtual bool at_home() = 0;
};

}  // namespace lfh::robot
