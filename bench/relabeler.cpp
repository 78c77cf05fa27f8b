// lfh-bench relabeler: relabeling queries per second through the service (queue, workers, the
// openai backend's HTTP client and answer parsing) against lfh-vlm-stub answering after a fixed
// latency L, for concurrency C; the bound is C / L queries per second, and the figure is the
// ratio to it.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "bench/bench.hpp"
#include "common/error.hpp"
#include "common/log.hpp"
#include "common/subprocess.hpp"
#include "relabeler/openai.hpp"
#include "relabeler/service.hpp"

namespace lfh::bench {
namespace {

struct RelabelerOptions {
  std::vector<int> concurrency = {1, 8, 32, 64};
  int latency_ms = 200;
  int groups = 0;  // 0: 4 * C per concurrency
  int k = 4;
};

TrajectoryGroup bench_group(int i, int k) {
  TrajectoryGroup g;
  g.group_id = "bench-" + std::to_string(i);
  g.instruction = "pick up the blue cube";
  g.scene_objects = {"red cube", "green cube", "blue cube", "bowl", "plate", "mug"};
  for (int t = 0; t < k; ++t) {
    Trajectory tr;
    Image f;
    f.encoding = ImageEncoding::Jpeg;
    f.data.assign(4000, static_cast<uint8_t>(t));  // a 128² JPEG's size
    tr.relabel_frames = {f, f, f, f, f};
    tr.steps.resize(1);
    tr.reward = t == 0 ? 1.f : 0.f;
    g.trajectories.push_back(tr);
  }
  return g;
}

int run_relabeler(const RelabelerOptions& o, const std::string& stub_bin) {
  log::init({"bench", "0", "warn", ""});
  const std::string dir = "/tmp/lfh-bench-relabeler-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/script.json") << R"({"rules": [
    {"contains": "did not succeed", "content": "<think>ok</think><final>pick up the red cube</final>"},
    {"contains": "Did the robot", "content": "<answer>yes</answer>"}]})";
  Subprocess stub({stub_bin, "--script", dir + "/script.json", "--latency-ms", std::to_string(o.latency_ms),
                   "--threads", "256", "--log-level", "warn"},
                  dir);
  std::string url;
  for (int i = 0; i < 200 && url.empty(); ++i) {
    const std::string out = stub.out();
    if (const auto p = out.find("http://"); p != std::string::npos) url = out.substr(p, out.find('\n', p) - p);
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  if (url.empty()) throw Error("lfh-bench relabeler: lfh-vlm-stub did not start: " + stub.err());
  std::printf("lfh-bench relabeler: stub latency %d ms, K=%d (1 proposal + %d scores per group)\n", o.latency_ms, o.k,
              o.k);
  std::printf("  %5s %10s %12s %12s %8s\n", "C", "groups", "queries/s", "bound C/L", "ratio");
  for (int c : o.concurrency) {
    OpenAiConfig oc;
    oc.base_url = url;
    oc.timeout_s = 30;
    oc.check_words = true;
    relabeler::OpenAiBackend backend(oc);
    relabeler::Rules rules;
    rules.selection = "all";
    std::atomic<int> relabeled{0};
    relabeler::Service service(
        backend, rules, c, 1 << 20, "bench",
        [&](const HindsightGroup& h, const TrajectoryGroup&) { relabeled += h.status == HindsightStatus::Relabeled; });
    const int groups = o.groups > 0 ? o.groups : 4 * c;
    const auto t0 = Clock::now();
    for (int i = 0; i < groups; ++i) service.submit(bench_group(i, o.k));
    service.drain();
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    const auto st = service.stats();
    service.stop();
    const double qps = static_cast<double>(st.queries) / s, bound = c / (o.latency_ms / 1000.0);
    std::printf("  %5d %10d %12.1f %12.1f %8.3f%s\n", c, groups, qps, bound, qps / bound,
                relabeled == groups ? "" : "  (some groups were not relabeled)");
  }
  stub.signal(SIGINT);
  stub.wait();
  std::filesystem::remove_all(dir);
  return 0;
}

}  // namespace

void add_relabeler(CLI::App& app) {
  auto* cmd = app.add_subcommand("relabeler", "relabeling queries/s through lfh-vlm-stub against the bound C/L");
  auto o = std::make_shared<RelabelerOptions>();
  cmd->add_option("--concurrency", o->concurrency, "backend calls in flight (a list)")->delimiter(',');
  cmd->add_option("--latency-ms", o->latency_ms, "the stub's latency per answer");
  cmd->add_option("--groups", o->groups, "groups per concurrency (default 4 x C)");
  cmd->add_option("--k", o->k, "trajectories per group");
  cmd->callback([o] { run_relabeler(*o, std::string(LFH_BIN_DIR) + "/lfh-vlm-stub"); });
}

}  // namespace lfh::bench
