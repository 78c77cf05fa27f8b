#include "common/peer_watch.hpp"

#include <spdlog/fmt/fmt.h>
#include <unistd.h>

#include <iterator>

#include "common/error.hpp"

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
    // A process started again (a new incarnation of the same id) replaces the one before it,
    // which would otherwise stay silent for ever; a second live copy of an id stays beside it.
    const std::string id = s.role + "/" + s.process_id;
    const int64_t now = dds_time();
    for (auto it = seen_.begin(); it != seen_.end();) {
      const Status& o = it->second;
      const bool replaced = o.role == s.role && o.process_id == s.process_id && o.incarnation != s.incarnation &&
                            o.started_ns < s.started_ns &&
                            (o.state == ProcessState::Stopped || now - o.time_ns > 3'000'000'000);
      it = replaced ? seen_.erase(it) : std::next(it);
    }
    seen_[id + "/" + s.incarnation] = std::move(s);
  }
}

std::vector<std::pair<Status, Status>> PeerWatch::duplicates(double silent_s) const {
  const int64_t now = dds_time();
  std::vector<std::pair<Status, Status>> out;
  for (auto a = seen_.begin(); a != seen_.end(); ++a)
    for (auto b = std::next(a); b != seen_.end(); ++b)
      if (a->second.role == b->second.role && a->second.process_id == b->second.process_id &&
          a->second.incarnation != b->second.incarnation && a->second.state != ProcessState::Stopped &&
          b->second.state != ProcessState::Stopped && !silent(a->second, now, silent_s) &&
          !silent(b->second, now, silent_s)) {
        const bool a_first = a->second.started_ns <= b->second.started_ns;
        out.emplace_back(a_first ? a->second : b->second, a_first ? b->second : a->second);
      }
  return out;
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

void refuse_second_copy(Participant& p, const std::string& role, const std::string& process_id,
                        std::chrono::milliseconds wait) {
  PeerWatch peers(p);
  const auto end = std::chrono::steady_clock::now() + wait;
  while (std::chrono::steady_clock::now() < end) {
    peers.poll(std::chrono::milliseconds(100));
    for (const auto& [key, s] : peers.seen()) {
      const bool twin = s.role == role && s.process_id == process_id && s.incarnation != process_incarnation() &&
                        s.state != ProcessState::Stopped && s.state != ProcessState::Failed &&
                        s.time_ns > process_started_ns();  // alive since this one started
      const bool first = s.started_ns < process_started_ns() ||
                         (s.started_ns == process_started_ns() && s.incarnation < process_incarnation());
      if (twin && first)
        throw Error(
            role + process_id + " already runs in this experiment (pid " + std::to_string(s.pid) + " on " + s.host +
            ", instance " + s.incarnation.substr(0, 8) +
            "): a second copy would mix its groups and heartbeats with the first's; give this one another --id");
    }
  }
}

}  // namespace lfh
