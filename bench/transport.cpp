// lfh-bench transport: TrajectoryGroup samples of a given size between two processes over lfh's
// transport (typed writer -> typed reader, C++ values both ends), against Cyclone's own ddsperf
// for the same payload size and the same Cyclone config, in the same run.
//
//   throughput: the publisher writes as fast as reliable flow control allows; the receiver
//               counts payload bytes between its first and last sample (ddsperf: pub / sub,
//               the mean of its per-second Mb/s lines after the first).
//   latency:    ping-pong, one sample in flight; half the round trip, median (ddsperf: ping /
//               pong, which also reports half the round trip; the median of its per-second
//               medians).
//
// With --secure PKI (a folder from launch_scripts/make_pki.sh) the baseline is lfh itself without
// DDS Security, in the same run: the ratios are then the cost of authentication, access control
// and encryption (both processes hold the actor identity, which may publish TrajectoryGroups).
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <csignal>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <regex>
#include <sstream>
#include <thread>

#include "bench/bench.hpp"
#include "common/dds.hpp"
#include "common/error.hpp"
#include "common/log.hpp"
#include "common/process.hpp"
#include "common/shutdown.hpp"
#include "common/subprocess.hpp"
#include "common/topics.hpp"

namespace lfh::bench {
namespace {

using namespace std::chrono_literals;

struct Options {
  std::vector<std::string> sizes = {"1MiB", "16MiB"};
  double seconds = 5;
  int roundtrips = 200;
  int domain = 180;
  std::string secure_pki;  // "" : against ddsperf; else secure lfh against plain lfh
  // peer mode
  bool peer = false;
};

size_t parse_size(const std::string& s) {
  std::smatch m;
  if (!std::regex_match(s, m, std::regex(R"((\d+)\s*(B|KiB|MiB|kB|MB)?)")))
    throw Error("size '" + s + "': expected a number with B, KiB or MiB");
  size_t n = std::stoull(m[1]);
  const std::string u = m[2];
  if (u == "KiB") n <<= 10;
  if (u == "MiB") n <<= 20;
  if (u == "kB") n *= 1000;
  if (u == "MB") n *= 1000000;
  return n;
}

// A group whose payload is one frame of `bytes` bytes (what dominates a real group).
TrajectoryGroup sized_group(size_t bytes) {
  TrajectoryGroup g;
  g.experiment = "bench";
  g.instruction = "pick up the red cube";
  Trajectory t;
  Step s;
  s.frame = {64, 64, 3, ImageEncoding::RawRgb8, std::vector<uint8_t>(bytes)};
  for (size_t i = 0; i < bytes; ++i) s.frame.data[i] = static_cast<uint8_t>(i * 7);
  t.steps.push_back(std::move(s));
  g.trajectories.push_back(std::move(t));
  return g;
}

size_t frame_bytes(const TrajectoryGroup& g) {
  return g.trajectories.empty() || g.trajectories[0].steps.empty() ? 0 : g.trajectories[0].steps[0].frame.data.size();
}

TransportConfig transport_on(int domain, const std::string& pki = "") {
  TransportConfig t;
  t.domain_id = static_cast<uint32_t>(domain);
  t.security.pki = pki;
  if (!pki.empty()) t.security.identity = "actor";
  return t;
}

// The peer: counts throughput samples (reports on the "end" sample) and echoes pings.
int run_peer(int domain, const std::string& pki) {
  Domain d(transport_on(domain, pki));
  Participant tp(d, "bench.tp"), ping(d, "bench.ping"), pong(d, "bench.pong");
  Reader<TrajectoryGroup> data(tp);
  Reader<TrajectoryGroup> pings(ping);
  Writer<TrajectoryGroup> pongs(pong);
  std::printf("ready\n");
  std::fflush(stdout);
  // Pings are answered on their own thread so that a ping never waits behind data.
  std::thread echo([&] {
    while (!shutdown::requested())
      for (auto& g : pings.take(100ms, 4)) pongs.write(g);
  });
  size_t n = 0, bytes = 0;
  std::chrono::steady_clock::time_point first, last;
  while (!shutdown::requested()) {
    for (auto& g : data.take(100ms, 16)) {
      if (g.group_id == "end") {
        const double dt = std::chrono::duration<double>(last - first).count();
        // The first sample opens the interval: count the bytes of the others.
        const size_t counted = n > 1 ? bytes - bytes / n : 0;
        std::printf("throughput %zu samples %.6f s %.1f MB/s\n", n, dt, dt > 0 ? counted / dt / 1e6 : 0.0);
        std::fflush(stdout);
        n = bytes = 0;
        continue;
      }
      const auto now = std::chrono::steady_clock::now();
      if (n == 0) first = now;
      last = now;
      ++n;
      bytes += frame_bytes(g);
    }
  }
  echo.join();
  return 0;
}

bool wait_line(Subprocess& p, const std::string& text, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (p.out().find(text) == std::string::npos) {
    if (!p.running() || std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Figures {
  double mb_s = 0;        // payload MB/s
  double latency_us = 0;  // median half round trip
};

Figures measure_lfh(const Options& o, size_t size, const std::string& pki, const std::string& self,
                    const std::string& logs) {
  std::vector<std::string> args{self, "transport", "--peer", "--domain", std::to_string(o.domain)};
  if (!pki.empty()) args.insert(args.end(), {"--secure", pki});
  Subprocess peer(args, logs);
  if (!wait_line(peer, "ready", 20s)) throw Error("bench peer did not start: " + peer.err());
  Domain d(transport_on(o.domain, pki));
  Participant tp(d, "bench.tp"), ping(d, "bench.ping"), pong(d, "bench.pong");
  Writer<TrajectoryGroup> data(tp);
  Writer<TrajectoryGroup> pings(ping);
  Reader<TrajectoryGroup> pongs(pong);
  if (!data.wait_for_readers(1, 20s) || !pings.wait_for_readers(1, 20s) || !pongs.wait_for_writers(1, 20s))
    throw Error("bench peer did not match within 20 s");

  Figures f;
  TrajectoryGroup g = sized_group(size);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.seconds);
  for (uint64_t i = 0; std::chrono::steady_clock::now() < end && !shutdown::requested(); ++i) {
    g.group_id = "tp-" + std::to_string(i);
    data.write(g);
  }
  TrajectoryGroup stop;
  stop.group_id = "end";
  data.write(stop);
  if (!wait_line(peer, "throughput", 60s)) throw Error("bench peer reported no throughput: " + peer.err());
  std::smatch m;
  const std::string out = peer.out();
  if (std::regex_search(out, m, std::regex(R"(throughput \d+ samples [\d.]+ s ([\d.]+) MB/s)")))
    f.mb_s = std::stod(m[1]);

  std::vector<double> half_rtt;
  for (int i = 0; i < o.roundtrips && !shutdown::requested(); ++i) {
    g.group_id = "ping-" + std::to_string(i);
    const auto t0 = std::chrono::steady_clock::now();
    pings.write(g);
    std::vector<TrajectoryGroup> got;
    while (got.empty() && std::chrono::steady_clock::now() - t0 < 10s) got = pongs.take(100ms, 1);
    if (got.empty()) throw Error("ping " + std::to_string(i) + " got no pong within 10 s");
    half_rtt.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / 2);
  }
  f.latency_us = median(half_rtt);
  peer.signal(SIGTERM);
  peer.wait(10s);
  return f;
}

Figures measure_ddsperf(const Options& o, size_t size, const std::string& config_uri, const std::string& logs) {
  // ddsperf gets the config and the allocator settings lfh's processes give themselves.
  const std::vector<std::string> env = {"CYCLONEDDS_URI=" + config_uri, "MALLOC_MMAP_THRESHOLD_=268435456",
                                        "MALLOC_TRIM_THRESHOLD_=1073741824", "MALLOC_TOP_PAD_=67108864"};
  const std::string domain = std::to_string(o.domain + 1);
  const std::string secs = std::to_string(static_cast<int>(std::ceil(o.seconds)) + 1);
  const std::string sz = std::to_string(size);
  Figures f;
  {
    Subprocess sub({"ddsperf", "-i", domain, "-k", "all", "-D", secs, "sub"}, logs, env);
    std::this_thread::sleep_for(500ms);
    Subprocess pub({"ddsperf", "-i", domain, "-k", "all", "-D", secs, "pub", "size", sz}, logs, env);
    pub.wait(std::chrono::seconds(60));
    sub.wait(std::chrono::seconds(10));
    std::vector<double> rates;
    const std::string out = sub.out();
    const std::regex line(R"(size (\d+) total \d+ lost \d+ delta \d+ lost \d+ rate [\d.]+ kS/s ([\d.]+) Mb/s)");
    for (auto it = std::sregex_iterator(out.begin(), out.end(), line); it != std::sregex_iterator(); ++it)
      rates.push_back(std::stod((*it)[2]) / 8.0);                                            // Mb/s -> MB/s
    if (rates.size() >= 3) rates = std::vector<double>(rates.begin() + 1, rates.end() - 1);  // drop ramp-up and tail
    if (rates.empty()) throw Error("ddsperf sub printed no rate: " + sub.err() + out.substr(0, 400));
    f.mb_s = std::accumulate(rates.begin(), rates.end(), 0.0) / rates.size();
  }
  {
    Subprocess pong({"ddsperf", "-i", domain, "-D", secs, "pong"}, logs, env);
    std::this_thread::sleep_for(500ms);
    Subprocess ping({"ddsperf", "-i", domain, "-D", secs, "ping", "size", sz}, logs, env);
    ping.wait(std::chrono::seconds(60));
    pong.wait(std::chrono::seconds(10));
    std::vector<double> medians;
    const std::string out = ping.out();
    const std::regex line(R"(size \d+ mean [\d.]+us min [\d.]+us 50% ([\d.]+)us)");
    for (auto it = std::sregex_iterator(out.begin(), out.end(), line); it != std::sregex_iterator(); ++it)
      medians.push_back(std::stod((*it)[1]));
    if (medians.empty()) throw Error("ddsperf ping printed no latency: " + ping.err() + out.substr(0, 400));
    f.latency_us = median(medians);
  }
  return f;
}

// Size by size: `ours` against `base`, both measured in this run. Throughput ratio ours / base,
// latency ratio base / ours (higher is better for both).
template <class Ours, class Base>
void compare(const Options& o, const char* ours_name, const char* base_name, Ours&& ours, Base&& base) {
  const auto col = [](const char* who, const char* what) { return std::string(who) + " " + what; };
  std::printf("%-8s | %12s %12s %7s | %14s %14s %7s\n", "size", col(ours_name, "MB/s").c_str(),
              col(base_name, "MB/s").c_str(), "ratio", col(ours_name, "lat us").c_str(),
              col(base_name, "lat us").c_str(), "ratio");
  std::fflush(stdout);
  for (const auto& s : o.sizes) {
    const size_t size = parse_size(s);
    const Figures a = ours(size), b = base(size);
    std::printf("%-8s | %12.1f %12.1f %7.2f | %14.0f %14.0f %7.2f\n", s.c_str(), a.mb_s, b.mb_s, a.mb_s / b.mb_s,
                a.latency_us, b.latency_us, b.latency_us / a.latency_us);
    std::fflush(stdout);
  }
}

int run(const Options& o) {
  log::init({"bench", "0", "warn", ""});
  shutdown::install_handlers();
  tune_allocator_for_large_samples();
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  if (o.peer) return run_peer(o.domain, o.secure_pki);
  const std::string logs = std::filesystem::temp_directory_path() / ("lfh-bench-" + std::to_string(getpid()));
  std::filesystem::create_directories(logs);
  const auto lfh = [&](const std::string& pki) {
    return [&, pki](size_t size) { return measure_lfh(o, size, pki, self, logs); };
  };

  if (!o.secure_pki.empty()) {
    std::printf(
        "lfh-bench transport --secure: TrajectoryGroup between two processes with DDS Security (%s) vs "
        "without (same run)\n",
        o.secure_pki.c_str());
    compare(o, "secure", "plain", lfh(o.secure_pki), lfh(""));
    std::printf("throughput ratio = secure / plain; latency ratio = plain / secure (1.0: security costs nothing)\n");
    return 0;
  }
  // ddsperf runs with exactly the Cyclone config lfh's processes use.
  const std::string config_uri = cyclone_xml(transport_on(o.domain));
  std::printf("lfh-bench transport: TrajectoryGroup between two processes vs ddsperf (same config, same run)\n");
  compare(o, "lfh", "ddsperf", lfh(""), [&](size_t size) { return measure_ddsperf(o, size, config_uri, logs); });
  std::printf("throughput ratio = lfh / ddsperf; latency ratio = ddsperf / lfh (both: higher is better, aim >= 0.8)\n");
  return 0;
}

}  // namespace

void add_transport(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* c = app.add_subcommand("transport", "TrajectoryGroup throughput and latency vs ddsperf");
  c->add_option("--sizes", o->sizes, "payload sizes")->delimiter(',');
  c->add_option("--seconds", o->seconds, "throughput phase length per size");
  c->add_option("--roundtrips", o->roundtrips, "ping-pong round trips per size");
  c->add_option("--domain", o->domain, "DDS domain (ddsperf uses the next one)");
  c->add_option("--secure", o->secure_pki, "compare DDS Security (this make_pki.sh folder) against plain lfh");
  c->add_flag("--peer", o->peer, "(internal) run as the receiving peer");
  c->callback([o] {
    const int rc = run(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace lfh::bench
