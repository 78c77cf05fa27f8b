#include "actor/robot/terminal.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <mutex>
#include <sstream>

namespace lfh::robot {
namespace {

// The line for a state, "" when there is nothing to say: the desk's prompt, and the keys.
std::string state_line(const nlohmann::json& s) {
  const std::string phase = s["phase"];
  const int ep = s["episode"].get<int>() + 1;
  const size_t k = s["k"];
  std::string keys;
  if (phase == "waiting_reset") {
    if (!s["arm"]["fault"].get<std::string>().empty())
      keys = "c y: recover";
    else if (!s["arm"]["at_home"].get<bool>())
      keys = "h y: move home (the area is clear)";
    else
      keys = "r: reset done";
  } else if (phase == "running") {
    keys = s["intervening"].get<bool>() ? "m DX DY DZ [c]: your command; t: back to the policy; e: emergency stop"
                                        : "s: success, ends it now; t: take over; e: emergency stop";
  } else if (phase == "waiting_reward") {
    keys = "s success, f failure, u unsure (video in the run folder)";
  } else if (phase == "waiting_publish") {
    keys = "p publish, or s N / f N to correct episode N";
  } else if (phase != "homing" && phase != "recovering") {
    return "";
  }
  // The episode-numbered forms the rehearsal's tests wait for.
  std::string line;
  if (phase == "waiting_reset")
    line = "episode " + std::to_string(ep) + "/" + std::to_string(k) + ": arrange the scene";
  else if (phase == "running")
    line = "episode " + std::to_string(ep) + " running";
  else if (phase == "waiting_reward")
    line = "episode " + std::to_string(ep) + " over";
  else if (phase == "waiting_publish")
    line = "group complete, rewards " + s["rewards"].dump();
  else
    line = phase == "homing" ? "moving home" : "recovering";
  line += ". " + s["prompt"].get<std::string>();
  if (!keys.empty()) line += "  [" + keys + "]";
  if (s["estop"].get<bool>()) line = "EMERGENCY STOP engaged (" + s["estop_by"].get<std::string>() + "): x releases";
  if (!s["message"].get<std::string>().empty()) line += "  [" + s["message"].get<std::string>() + "]";
  return line;
}

}  // namespace

std::string press_line(Desk& desk, const std::string& line) {
  std::istringstream in(line);
  std::string key, arg;
  in >> key >> arg;
  int n = 0;
  const bool numbered = !arg.empty() && std::all_of(arg.begin(), arg.end(), ::isdigit) && (n = std::stoi(arg), true);
  if (key == "r") return desk.press_reset_done();
  if (key == "h") return desk.press_move_home(arg == "y");
  if (key == "c") return desk.press_recover(arg == "y");
  if (key == "s" || key == "f" || key == "u") {
    const int episode = numbered ? n - 1 : desk.state()["episode"].get<int>();
    return key == "u" ? desk.press_unsure(episode) : desk.press_reward(episode, key == "s");
  }
  if (key == "p") return desk.press_publish();
  if (key == "e") {
    desk.press_estop("terminal");
    return "";
  }
  if (key == "x") return desk.press_release();
  if (key == "t") return desk.press_take_over(!desk.state()["intervening"].get<bool>());
  if (key == "m") {  // m DX DY DZ [c]: the person's command while they drive (c: gripper closed)
    std::istringstream rest(line.substr(line.find('m') + 1));
    HumanCommand c;
    c.source = "terminal";
    std::string grip;
    if (!(rest >> c.delta[0] >> c.delta[1] >> c.delta[2]))
      return "m needs DX DY DZ in [-1, 1] (and c to close the gripper)";
    rest >> grip;
    for (auto& d : c.delta) d = std::clamp(d, -1.f, 1.f);
    c.close_gripper = grip == "c";
    desk.human_command(c);
    return "";
  }
  if (key.empty()) return "";
  return "unknown key '" + key + "' (r, h y, c y, s, f, u, s N, f N, u N, p, e, x, t, m DX DY DZ [c])";
}

Terminal::Terminal(Desk& desk, int in_fd) : desk_(desk), fd_(in_fd) {
  // Printed when it changes: a state change that leaves the line as it was says nothing new.
  // (Listeners run on whichever thread changed the state: the actor's or this one.)
  struct Last {
    std::mutex mutex;
    std::string line;
  };
  desk_.on_change([last = std::make_shared<Last>()](const nlohmann::json& s) {
    const std::string line = state_line(s);
    std::lock_guard lock(last->mutex);
    if (line.empty() || line == last->line) return;
    last->line = line;
    std::fprintf(stderr, "robot> %s\n", line.c_str());
  });
  thread_ = std::thread([this] { run(); });
}

Terminal::~Terminal() {
  stopping_ = true;
  thread_.join();
}

void Terminal::run() {
  std::string pending;
  char buf[256];
  while (!stopping_) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, 200) <= 0) continue;
    const ssize_t n = read(fd_, buf, sizeof buf);
    if (n <= 0) return;  // end of input: the page (if any) or a restart takes over
    pending.append(buf, static_cast<size_t>(n));
    for (size_t nl; (nl = pending.find('\n')) != std::string::npos;) {
      const std::string line = pending.substr(0, nl);
      pending.erase(0, nl + 1);
      const std::string refused = press_line(desk_, line);
      if (!refused.empty()) std::fprintf(stderr, "robot> %s\n", refused.c_str());
    }
  }
}

}  // namespace lfh::robot
