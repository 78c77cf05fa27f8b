#include "common/peer_watch.hpp"

#include <spdlog/fmt/fmt.h>
#include <unistd.h>

namespace lfh {

PeerWatch::PeerWatch(Participant& p) : reader_(p) {}

void PeerWatch::poll() {
  for (auto& s : reader_.take(std::chrono::milliseconds(0), 256)) {
    const std::string key = s.role + "/" + s.process_id;
    seen_[key] = std::move(s);
  }
}

std::string PeerWatch::describe(const std::string& role, double silent_s) const {
  const int64_t now = dds_time();
  std::string out;
  for (const auto& [key, s] : seen_) {
    if (s.role != role) continue;
    const double age = (now - s.time_ns) / 1e9;
    std::string what;
    if (s.state == ProcessState::Stopped)
      what = fmt::format("stopped ({:.0f} s ago)", age);
    else if (age > silent_s)
      what = fmt::format("SILENT {:.0f} s (last {} on {})", age, to_string(s.state), s.host);
    else
      what = fmt::format("{} ({:.1f} s ago)", to_string(s.state), age);
    out += (out.empty() ? "" : ", ") + s.role + s.process_id + " " + what;
  }
  return out.empty() ? "none heard" : out;
}

int PeerWatch::alive(const std::string& role, double silent_s) const {
  const int64_t now = dds_time();
  int n = 0;
  for (const auto& [key, s] : seen_)
    n += s.role == role && s.state != ProcessState::Stopped && (now - s.time_ns) / 1e9 <= silent_s;
  return n;
}

std::vector<Status> PeerWatch::others(const std::string& role, double silent_s) const {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  const int64_t now = dds_time();
  std::vector<Status> out;
  for (const auto& [key, s] : seen_)
    if (s.role == role && s.state != ProcessState::Stopped && (now - s.time_ns) / 1e9 <= silent_s &&
        !(s.pid == getpid() && s.host == host))
      out.push_back(s);
  return out;
}

}  // namespace lfh
