// The person in the loop without a browser (robot.reward: terminal): each state change is
// printed, and a line on standard input presses a button:
//   r    reset done    s / f  the current episode succeeded / failed   s N / f N  correct episode N
//   h y  move home     c y    recover from a fault (y: the confirmation) s while running: success, ends it now
//   p    publish       e      emergency stop                            x          release it
#pragma once

#include <atomic>
#include <thread>

#include "actor/robot/desk.hpp"

namespace lfh::robot {

class Terminal {
 public:
  Terminal(Desk& desk, int in_fd = 0);
  ~Terminal();

 private:
  void run();
  Desk& desk_;
  int fd_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

// What one typed line does (a test calls it directly): "" or the reason it did nothing.
std::string press_line(Desk& desk, const std::string& line);

}  // namespace lfh::robot
