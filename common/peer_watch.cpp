#include "common/peer_watch.hpp"

#include <spdlog/fmt/fmt.h>
#include <unistd.h>

namespace lfh {
namespace {

double age_s(const Status& s, int64_t now) { return (now - s.time_ns) / 1e9; }

// The one rule of silence: no STOPPED heartbeat, and the last one older than the limit.
bool silent(const Status& s, int64_t now, double silent_s) {
  return s.state != ProcessState::Stopped && age_s(s, now) > silent_s;
}

}  // namespace

PeerWatch::PeerWatch(Participant& p) : reader_(p), pid_(getpid()) {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  host_ = host;
}

void PeerWatch::poll(std::chrono::milliseconds wait) {
  for (auto& s : reader_.take(wait, 256)) {
    const std::string key = s.role + "/" + s.process_id;
    seen_[key] = std::move(s);
  }
}

std::string PeerWatch::describe(const std::string& role, double silent_s) const {
  const int64_t now = dds_time();
  std::string out;
  for (const auto& [key, s] : seen_) {
    if (s.role != role) continue;
    const double age = age_s(s, now);
    std::string what;
    if (s.state == ProcessState::Stopped)
      what = fmt::format("stopped ({:.0f} s ago)", age);
    else if (silent(s, now, silent_s))
      what = fmt::format("SILENT {:.0f} s (last {} on {})", age, to_string(s.state), s.host);
    else
      what = fmt::format("{} ({:.1f} s ago)", to_string(s.state), age);
    out += (out.empty() ? "" : ", ") + s.role + s.process_id + " " + what;
  }
  return out.empty() ? "none heard" : out;
}

const Status* PeerWatch::first_silent(double silent_s) const {
  const int64_t now = dds_time();
  for (const auto& [key, s] : seen_)
    if (silent(s, now, silent_s)) return &s;
  return nullptr;
}

std::vector<Status> PeerWatch::others(const std::string& role, double silent_s) const {
  const int64_t now = dds_time();
  std::vector<Status> out;
  for (const auto& [key, s] : seen_)
    if (s.role == role && s.state != ProcessState::Stopped && !silent(s, now, silent_s) &&
        !(s.pid == pid_ && s.host == host_))
      out.push_back(s);
  return out;
}

}  // namespace lfh
