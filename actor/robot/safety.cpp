#include "actor/robot/safety.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace lfh::robot {

void check_limits(const SafetyLimits& l) {
  static const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k)
    if (!(l.workspace_min[k] < l.workspace_max[k]))
      throw Error(std::string("robot.safety: workspace_min ") + axis[k] + " (" + std::to_string(l.workspace_min[k]) +
                  ") must be below workspace_max " + axis[k] + " (" + std::to_string(l.workspace_max[k]) + ")");
  if (!(l.max_step_m > 0)) throw Error("robot.safety: max_step_m must be positive");
  if (!(l.max_delta_m > 0)) throw Error("robot.safety: max_delta_m must be positive");
  if (!(l.watchdog_s > 0)) throw Error("robot.safety: watchdog_s must be positive");
  if (l.joint_margin_rad < 0) throw Error("robot.safety: joint_margin_rad must not be negative");
}

SafeCommand make_safe(const float* action, const RobotState& state, bool gripper_closed, const SafetyLimits& l,
                      const JointLimits& joints) {
  SafeCommand s;
  s.command.close_gripper = gripper_closed;
  for (size_t j = 0; j < state.joints.size() && j < joints.lower.size() && j < joints.upper.size(); ++j) {
    const double q = state.joints[j];
    if (q < joints.lower[j] + l.joint_margin_rad || q > joints.upper[j] - l.joint_margin_rad) {
      s.joint_violation = "joint " + std::to_string(j + 1) + " at " + std::to_string(q) + " rad is within " +
                          std::to_string(l.joint_margin_rad) + " rad of its limits [" +
                          std::to_string(joints.lower[j]) + ", " + std::to_string(joints.upper[j]) + "]";
      return s;  // no motion at all
    }
  }
  for (int k = 0; k < 4; ++k)
    if (!std::isfinite(action[k])) {
      s.refused = true;
      return s;
    }
  std::array<double, 3> d{};
  for (int k = 0; k < 3; ++k) {
    const double a = std::clamp(static_cast<double>(action[k]), -1.0, 1.0);
    s.clipped_action |= a != action[k];
    d[k] = a * l.max_delta_m;
  }
  s.clipped_action |= std::abs(action[3]) > 1.f;
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (len > l.max_step_m) {
    s.clipped_step = true;
    for (auto& x : d) x *= l.max_step_m / len;
  }
  for (int k = 0; k < 3; ++k) {
    // The deltas that end inside the box; from outside it (a start pose, a person's nudge) the
    // ones that do not go further out.
    const double lo = std::min(0.0, l.workspace_min[k] - state.ee_position[k]);
    const double hi = std::max(0.0, l.workspace_max[k] - state.ee_position[k]);
    const double kept = std::clamp(d[k], lo, hi);
    s.clipped_box |= kept != d[k];
    d[k] = kept;
  }
  s.command.delta = d;
  s.command.close_gripper = action[3] <= 0.f;  // the sim controller's rule: > 0 open
  return s;
}

Watchdog::Watchdog(std::chrono::duration<double> timeout, std::function<void()> halt)
    : timeout_(timeout), halt_(std::move(halt)), thread_([this] { run(); }) {}

Watchdog::~Watchdog() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void Watchdog::arm() {
  std::lock_guard lock(mutex_);
  armed_ = true;
  tripped_ = false;
  last_ = std::chrono::steady_clock::now();
  cv_.notify_all();
}

void Watchdog::disarm() {
  std::lock_guard lock(mutex_);
  armed_ = false;
}

void Watchdog::feed() {
  std::lock_guard lock(mutex_);
  last_ = std::chrono::steady_clock::now();
}

void Watchdog::run() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    if (!armed_) {
      cv_.wait(lock);
      continue;
    }
    const auto deadline = last_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(timeout_);
    if (std::chrono::steady_clock::now() >= deadline) {
      armed_ = false;
      tripped_ = true;
      lock.unlock();
      halt_();
      lock.lock();
      continue;
    }
    cv_.wait_until(lock, deadline);
  }
}

}  // namespace lfh::robot
