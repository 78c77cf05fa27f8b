#include "actor/robot/live_views.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <map>

#include "common/error.hpp"

namespace lfh::robot {

LiveViews::LiveViews(Desk& desk, std::vector<std::unique_ptr<View>> views, int size, double fps)
    : desk_(desk), views_(std::move(views)), size_(size), fps_(fps) {
  if (fps_ <= 0) throw Error("live views: the frame rate must be positive, not " + std::to_string(fps_));
  thread_ = std::thread([this] { run(); });
}

LiveViews::~LiveViews() {
  stopping_ = true;
  thread_.join();
}

void LiveViews::run() {
  const auto period =
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1.0 / fps_));
  std::map<std::string, std::string> failing;  // a camera's error is logged when it changes, not every frame
  auto next = std::chrono::steady_clock::now();
  while (!stopping_) {
    for (auto& v : views_) {
      std::string error;
      try {
        desk_.set_view(v->name(), jpeg_bytes(v->square(size_), 80));
        ++frames_;
      } catch (const std::exception& e) {
        error = e.what();  // the episode loop's own read of the camera stops the actor if it persists
      }
      if (error != failing[v->name()]) {
        if (!error.empty()) spdlog::warn("live view {}: {}", v->name(), error);
        failing[v->name()] = error;
      }
    }
    next += period;
    const auto now = std::chrono::steady_clock::now();
    if (next < now) next = now;  // slower than the rate: no burst to catch up
    std::this_thread::sleep_until(next);
  }
}

}  // namespace lfh::robot
