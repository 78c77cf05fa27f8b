#include "actor/robot/teleop.hpp"

#include <fcntl.h>
#include <linux/input.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "common/error.hpp"

namespace lfh::robot {
namespace {

// The policy axis (0 x forward, 1 y left, 2 z up) an event axis drives, and its sign: a stick
// pushed up reads negative, and pushed right means -y.
struct AxisMap {
  int axis = -1;
  float sign = 1;
};

AxisMap map_abs(int code) {
  switch (code) {
    case ABS_Y:
      return {0, -1};
    case ABS_X:
      return {1, -1};
    case ABS_Z:
    case ABS_RY:
      return {2, -1};
    default:
      return {};
  }
}

AxisMap map_rel(int code) {
  switch (code) {
    case REL_Y:
      return {0, -1};
    case REL_X:
      return {1, -1};
    case REL_Z:
      return {2, -1};
    default:
      return {};
  }
}

}  // namespace

Teleop::Teleop(Desk& desk, TeleopOptions o) : desk_(desk), o_(std::move(o)) {
  fd_ = ::open(o_.device.c_str(), O_RDONLY | O_NONBLOCK);
  if (fd_ < 0)
    throw Error("robot.teleop_device " + o_.device + ": cannot open it: " + std::strerror(errno) +
                " (the input group's read permission? `ls -l /dev/input/by-id`)");
  thread_ = std::thread([this] { run(); });
  spdlog::info("teleop: {} (button 1 takes over or gives back, button 2 the gripper, the axes drive)", o_.device);
}

Teleop::~Teleop() {
  stopping_ = true;
  thread_.join();
  ::close(fd_);
}

void Teleop::run() {
  std::array<float, 3> axes{};
  std::array<std::pair<int, int>, ABS_CNT> range{};  // per absolute axis: min, max (EVIOCGABS)
  for (int code : {ABS_X, ABS_Y, ABS_Z, ABS_RY}) {
    input_absinfo info{};
    range[code] = ::ioctl(fd_, EVIOCGABS(code), &info) == 0 && info.maximum > info.minimum
                      ? std::pair{info.minimum, info.maximum}
                      : std::pair{-32768, 32767};  // a file or a pipe: a gamepad's usual range
  }
  bool closed = false, warned = false;
  const auto send = [&] {
    HumanCommand c;
    c.delta = axes;
    c.close_gripper = closed;
    c.source = "gamepad";
    desk_.human_command(c);
  };
  while (!stopping_) {
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, 50);
    if (ready > 0 && !(p.revents & POLLIN)) {  // hung up (unplugged, a pipe's writer gone)
      if (!warned) spdlog::error("teleop: {} hung up: the arm holds when you drive", o_.device);
      warned = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      continue;
    }
    if (ready > 0) {
      input_event ev{};
      const ssize_t n = ::read(fd_, &ev, sizeof ev);
      if (n == static_cast<ssize_t>(sizeof ev)) {
        ++events_;
        const float dz = static_cast<float>(o_.dead_zone);
        if (ev.type == EV_ABS && ev.code < ABS_CNT) {
          const AxisMap m = map_abs(ev.code);
          if (m.axis >= 0) {
            const auto [lo, hi] = range[ev.code];
            float v = 2.f * static_cast<float>(ev.value - lo) / static_cast<float>(hi - lo) - 1.f;
            if (std::abs(v) < dz) v = 0;
            axes[m.axis] = std::clamp(m.sign * v, -1.f, 1.f);
          }
        } else if (ev.type == EV_REL) {
          const AxisMap m = map_rel(ev.code);
          if (m.axis >= 0) {
            float v = static_cast<float>(ev.value / o_.rel_scale);
            if (std::abs(v) < dz) v = 0;
            axes[m.axis] = std::clamp(m.sign * v, -1.f, 1.f);
          }
        } else if (ev.type == EV_KEY && ev.value == 1) {  // a press (not the release, not a repeat)
          if (ev.code == BTN_SOUTH || ev.code == BTN_0) {
            const bool on = !desk_.state()["intervening"].get<bool>();
            const std::string why = desk_.press_take_over(on);
            if (!why.empty()) spdlog::info("teleop: {}", why);
          } else if (ev.code == BTN_EAST || ev.code == BTN_1) {
            closed = !closed;
          }
        }
        send();
        continue;
      }
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
        if (!warned)
          spdlog::error("teleop: {} stopped delivering ({}): the arm holds when you drive", o_.device,
                        n == 0 ? "end of input" : std::strerror(errno));
        warned = true;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    }
    // A held stick keeps the command fresh between events.
    if (std::any_of(axes.begin(), axes.end(), [](float a) { return a != 0; })) send();
  }
}

}  // namespace lfh::robot
