// A gamepad or a SpaceMouse through Linux evdev (/dev/input/eventN, robot.teleop_device): its
// first button takes over the running episode or gives it back, its second opens or closes the
// gripper, and its axes drive the arm while the person has it (Desk::human_command), through
// the same Safety layer as the policy. Axes: a stick's or a SpaceMouse's x / y / z (ABS_X/Y/Z
// or REL_X/Y/Z; a gamepad's right stick ABS_RY as z), scaled by their range (EVIOCGABS, or
// `rel_scale` for relative axes) to [-1, 1] with a dead zone. A thread reads the device; an
// error on it (unplugged) is logged once and the desk holds the arm still (no fresh command).
#pragma once

#include <atomic>
#include <string>
#include <thread>

#include "actor/robot/desk.hpp"

namespace lfh::robot {

struct TeleopOptions {
  std::string device;      // /dev/input/eventN (or any file of struct input_event records)
  double dead_zone = 0.1;  // of the axis range
  double rel_scale = 350;  // a relative axis' value at full deflection (a SpaceMouse's)
};

class Teleop {
 public:
  // Opens the device; throws lfh::Error naming it when it cannot be read.
  Teleop(Desk& desk, TeleopOptions o);
  ~Teleop();
  Teleop(const Teleop&) = delete;
  Teleop& operator=(const Teleop&) = delete;
  uint64_t events() const { return events_; }  // input events read

 private:
  void run();
  Desk& desk_;
  TeleopOptions o_;
  int fd_ = -1;
  std::atomic<bool> stopping_{false};
  std::atomic<uint64_t> events_{0};
  std::thread thread_;
};

}  // namespace lfh::robot
