// The page's live camera views: a thread of their own reads every view at a fixed rate,
// whatever the episode loop is doing (before the first episode, between episodes, while the
// person arranges the scene or the arm moves home), and hands the JPEG frames to the desk.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "actor/robot/camera.hpp"
#include "actor/robot/desk.hpp"

namespace lfh::robot {

class LiveViews {
 public:
  // `views` are read only on this object's thread (a simulated camera's renderer is made there).
  LiveViews(Desk& desk, std::vector<std::unique_ptr<View>> views, int size, double fps);
  ~LiveViews();
  LiveViews(const LiveViews&) = delete;
  LiveViews& operator=(const LiveViews&) = delete;
  uint64_t frames() const { return frames_; }  // frames handed to the desk, every camera

 private:
  void run();
  Desk& desk_;
  std::vector<std::unique_ptr<View>> views_;
  int size_;
  double fps_;
  std::atomic<bool> stopping_{false};
  std::atomic<uint64_t> frames_{0};
  std::thread thread_;
};

}  // namespace lfh::robot
