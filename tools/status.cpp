// lfh-status: prints the Status heartbeats of an experiment.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <map>

#include "common/dds.hpp"
#include "common/peer_watch.hpp"
#include "common/process.hpp"
#include "common/shutdown.hpp"
#include "common/topics.hpp"

namespace {

void print_table(const lfh::PeerWatch& peers, int64_t now_ns) {
  std::printf("%-12s %-8s %-9s %-6s %-8s %-9s %s\n", "role", "id", "state", "pid", "age(s)", "instance",
              "counters / last error");
  for (const auto& [key, s] : peers.seen()) {
    std::string counters;
    for (const auto& c : s.counters) counters += c.name + "=" + fmt::format("{:g}", c.value) + " ";
    if (!s.last_error.empty()) counters += "| error: " + s.last_error;
    std::printf("%-12s %-8s %-9s %-6d %-8.1f %-9s %s\n", s.role.c_str(), s.process_id.c_str(), lfh::to_string(s.state),
                s.pid, (now_ns - s.time_ns) / 1e9, s.incarnation.substr(0, 8).c_str(), counters.c_str());
  }
  // Two live processes with one role and id: their groups and heartbeats would be taken for one.
  for (const auto& [first, second] : peers.duplicates(10.0))
    std::printf(
        "DUPLICATE: %s%s runs twice: pid %d on %s (instance %s, started first) and pid %d on %s (instance %s)\n",
        first.role.c_str(), first.process_id.c_str(), first.pid, first.host.c_str(),
        first.incarnation.substr(0, 8).c_str(), second.pid, second.host.c_str(),
        second.incarnation.substr(0, 8).c_str());
  std::fflush(stdout);
}

int body(int argc, char** argv) {
  CLI::App app{"lfh-status: show the heartbeats of an experiment's processes"};
  lfh::ProcessOptions po;
  lfh::add_process_options(app, po);
  double wait_s = 2.0, stale_s = 0;
  bool watch = false;
  app.add_option("--wait", wait_s, "seconds to listen before printing");
  app.add_flag("--watch", watch, "keep printing every second until interrupted");
  app.add_option("--fail-stale", stale_s,
                 "supervise: print nothing, watch until interrupted, and exit 3 naming the first process whose "
                 "heartbeat is older than this many seconds (a stopped, hung or killed process)")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  const lfh::Config config = lfh::start_process("status", po);
  lfh::Domain domain(config.transport);
  lfh::Participant participant(domain, config.experiment);
  lfh::PeerWatch peers(participant);
  auto collect = [&](std::chrono::milliseconds d) {
    const auto end = std::chrono::steady_clock::now() + d;
    while (!lfh::shutdown::requested() && std::chrono::steady_clock::now() < end)
      peers.poll(std::chrono::milliseconds(100));
  };
  if (stale_s > 0) {
    while (!lfh::shutdown::requested()) {
      collect(std::chrono::milliseconds(500));
      const int64_t now = dds_time();
      if (const lfh::Status* s = peers.first_silent(stale_s)) {
        std::printf("stale: %s/%s (pid %d, %s) sent its last heartbeat %.1f s ago (limit %.1f s)\n", s->role.c_str(),
                    s->process_id.c_str(), s->pid, lfh::to_string(s->state), (now - s->time_ns) / 1e9, stale_s);
        std::fflush(stdout);
        return 3;
      }
    }
    return 0;
  }
  collect(std::chrono::milliseconds(static_cast<int64_t>(wait_s * 1000)));
  print_table(peers, dds_time());
  while (watch && !lfh::shutdown::requested()) {
    collect(std::chrono::milliseconds(1000));
    print_table(peers, dds_time());
  }
  return peers.seen().empty() ? 2 : 0;
}

}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-status", body, argc, argv); }
