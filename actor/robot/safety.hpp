// What the lab actor enforces whatever the policy outputs: a workspace box for the grip point,
// a translation limit per control period, margins to the joint limits, and a watchdog that
// halts the arm when no command arrives in time. Each check says what it changed, so an
// episode's log and the page can tell why the arm did not do what the policy asked.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "actor/robot/robot.hpp"

namespace lfh::robot {

struct SafetyLimits {
  std::array<double, 3> workspace_min{-0.35, -0.40, 0.01};  // grip point bounds, m (policy frame)
  std::array<double, 3> workspace_max{0.35, 0.40, 0.50};
  double max_delta_m = 0.03;       // the policy's action units: |a| = 1 is this translation
  double max_step_m = 0.03;        // largest translation per control period, m (whatever the scaling)
  double joint_margin_rad = 0.05;  // a joint this close to its limit ends the episode
  double watchdog_s = 0.5;         // no command for this long: the arm is halted
};

// Throws lfh::Error naming the setting when the limits make no sense (an empty box, a
// non-positive limit).
void check_limits(const SafetyLimits& l);

struct SafeCommand {
  Command command;
  bool refused = false;         // a non-finite action: replaced by "hold still, gripper as it is"
  bool clipped_action = false;  // a component outside [-1, 1]
  bool clipped_step = false;    // the translation was longer than max_step_m
  bool clipped_box = false;     // the target was outside the workspace box
  std::string joint_violation;  // "" or which joint is inside its margin: the episode ends
};

// The command for `action` (dx, dy, dz, gripper in the policy's [-1, 1] units) from `state`.
// `gripper_closed` is the gripper's current state (kept for a refused action).
SafeCommand make_safe(const float* action, const RobotState& state, bool gripper_closed, const SafetyLimits& l,
                      const JointLimits& joints);

// Halts the arm (calls `halt` once) when armed and no feed() came for `timeout`. The policy's
// inference, a stalled camera or a hung page must never leave an arm moving on its last command.
class Watchdog {
 public:
  Watchdog(std::chrono::duration<double> timeout, std::function<void()> halt);
  ~Watchdog();
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;
  void arm();                                // starts watching, counting from now
  void disarm();                             // between episodes
  void feed();                               // a command was sent
  bool tripped() const { return tripped_; }  // since the last arm()

 private:
  void run();
  std::chrono::duration<double> timeout_;
  std::function<void()> halt_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool armed_ = false, stopping_ = false;
  std::atomic<bool> tripped_{false};
  std::chrono::steady_clock::time_point last_;
  std::thread thread_;
};

}  // namespace lfh::robot
