// lfh-bench pipeline: learner steps per minute of the whole system (lfh-learner and N lfh-actor
// processes on actor.work: demand, GRPO, the base policy) at max_version_lag 0 and 1. At lag 0
// the actors idle while the learner updates and the learner idles while they roll; at lag 1 the
// next step's draws are rolled during the update. Baseline, same run: lag 0 with one actor.
// Each point discards its first steps (start-up, first weights) and times the rest from the
// learner's metrics (wall_s), so the figure is the steady state.
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <iomanip>
#include <ctime>
#include <regex>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/jsonl.hpp"
#include "bench/bench.hpp"
#include "common/error.hpp"
#include "common/shutdown.hpp"
#include "common/subprocess.hpp"

namespace lfh::bench {
namespace {

using namespace std::chrono_literals;

struct Options {
  std::vector<int> actors = {1, 2, 4};  // 8 and 16 on a machine with the cores for them
  std::vector<int> lags = {0, 1};
  int steps = 8;   // timed steps per point
  int warmup = 2;  // steps not timed
  int groups = 4;  // B
  int k = 4;
  int max_steps = 20;
  int domain = 186;
  std::string init = LFH_SOURCE_DIR "/data/base_policy";
};

struct Point {
  double steps_per_min = 0;
  double lag_mean = 0;  // mean version lag of the timed steps' groups
  double wait_s = 0;    // the learner's mean wait per timed step
  double waste = 0;     // groups thrown away (stale or unwanted) / groups rolled
  // The share of the timed window the actors spent rolling (and publishing) groups, from each
  // actor's per-group log lines: 1 is every actor always busy.
  double busy = 0, busy_min = 0;
};

using SysClock = std::chrono::system_clock;

// Seconds of [w0, w1] an actor spent rolling (and publishing) groups, from its log's
// "TIME ... group N task (policy vV): ..., T s, ..." lines: each group ran from TIME - T to TIME.
double busy_seconds(const std::string& log, SysClock::time_point w0, SysClock::time_point w1) {
  static const std::regex line(
      R"((\d{4}-\d\d-\d\d \d\d:\d\d:\d\d)\.(\d{3})[^\n]*\(policy v\d+\): [^\n]*?, ([0-9.]+) s, )");
  std::vector<std::pair<SysClock::time_point, SysClock::time_point>> spans;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), line); it != std::sregex_iterator(); ++it) {
    std::tm tm{};
    std::istringstream((*it)[1].str()) >> std::get_time(&tm, "%Y-%m-%d %H:%M:%S");
    tm.tm_isdst = -1;
    const auto end = SysClock::from_time_t(std::mktime(&tm)) + std::chrono::milliseconds(std::stoi((*it)[2]));
    const auto start =
        end - std::chrono::duration_cast<SysClock::duration>(std::chrono::duration<double>(std::stod((*it)[3])));
    const auto a = std::max(start, w0), b = std::min(end, w1);
    if (b > a) spans.emplace_back(a, b);
  }
  // The union, not the sum: a group's logged duration is rounded to 0.1 s, so consecutive spans
  // may overlap by a few milliseconds.
  std::sort(spans.begin(), spans.end());
  double s = 0;
  SysClock::time_point covered = w0;
  for (const auto& [a, b] : spans) {
    const auto from = std::max(a, covered);
    if (b > from) s += std::chrono::duration<double>(b - from).count();
    covered = std::max(covered, b);
  }
  return s;
}

Point measure(const Options& o, int actors, int lag, const std::string& dir) {
  const std::string tag = "a" + std::to_string(actors) + "-lag" + std::to_string(lag);
  const std::string cfg = dir + "/" + tag + ".yaml", metrics = dir + "/" + tag + ".jsonl";
  std::ofstream(cfg) << "experiment: bench-pipeline-" << tag << "\n"
                     << "transport: {domain_id: " << o.domain << "}\n"
                     << "policy: {image_size: 64}\n"
                     << "learner: {algorithm: grpo, groups_per_step: " << o.groups << ", max_version_lag: " << lag
                     << ", epochs: 2, micro_batch: 256, global_batch: 1024, steps: " << o.warmup + o.steps
                     << ", checkpoint_every: 1000}\n"
                     << "actor: {suite: heldout_compose, k: " << o.k << ", max_steps: " << o.max_steps
                     << ", seed: 1, work: demand}\n";
  const std::vector<std::string> env = {"LFH_TORCH_THREADS=1"};
  const std::string bin = LFH_BIN_DIR;
  Subprocess learner({bin + "/lfh-learner", "--config", cfg, "train", "--init", o.init, "--checkpoint-dir",
                      dir + "/ck-" + tag, "--metrics", metrics},
                     dir, env);
  std::vector<std::unique_ptr<Subprocess>> as;
  for (int i = 0; i < actors; ++i)
    as.push_back(std::make_unique<Subprocess>(
        std::vector<std::string>{bin + "/lfh-actor", "--config", cfg, "--id", std::to_string(i + 1)}, dir, env));
  // The timed window in wall-clock time: when the learner's metrics show the last untimed step
  // and the last step (polled; the actors' log lines carry wall-clock times).
  SysClock::time_point w0{}, w1{};
  int rc = -1;
  for (const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(30);
       std::chrono::steady_clock::now() < deadline;) {
    rc = learner.wait(50ms);
    if (w1 == SysClock::time_point{}) {  // lines so far: one per step
      const std::string text = read_text_file(metrics);
      const auto n = std::count(text.begin(), text.end(), '\n');
      if (n >= o.warmup && w0 == SysClock::time_point{}) w0 = SysClock::now();
      if (n >= o.warmup + o.steps) w1 = SysClock::now();
    }
    if (rc != -1) break;
  }
  for (auto& a : as) a->signal(SIGINT);
  for (auto& a : as) a->wait(30s);
  if (rc != 0)
    throw Error("bench pipeline " + tag + ": lfh-learner exited with " + std::to_string(rc) + ": " +
                learner.err().substr(0, 600));
  const auto m = read_jsonl(metrics);
  if (static_cast<int>(m.size()) < o.warmup + o.steps)
    throw Error("bench pipeline " + tag + ": " + std::to_string(m.size()) + " steps in " + metrics);
  Point p;
  const double t0 = m[o.warmup - 1]["wall_s"].get<double>(), t1 = m.back()["wall_s"].get<double>();
  p.steps_per_min = 60.0 * o.steps / (t1 - t0);
  const auto& last = m.back();
  const double thrown = last.value("dropped_stale", 0.0) + last.value("work_unwanted", 0.0);
  p.waste = thrown / (thrown + static_cast<double>(m.size()) * o.groups);
  for (int i = o.warmup; i < o.warmup + o.steps; ++i) {
    p.lag_mean += m[i]["lag_mean"].get<double>() / o.steps;
    p.wait_s += m[i]["time_wait_s"].get<double>() / o.steps;
  }
  p.busy_min = 1;
  for (auto& a : as) {
    const double b = busy_seconds(a->err(), w0, w1) / std::chrono::duration<double>(w1 - w0).count();
    p.busy += b / actors;
    p.busy_min = std::min(p.busy_min, b);
  }
  return p;
}

int run(const Options& o) {
  shutdown::install_handlers();
  if (o.warmup < 1) throw Error("bench pipeline: --warmup must be at least 1 (the first step times start-up)");
  const std::string dir = std::filesystem::temp_directory_path() / ("lfh-bench-pipeline-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::printf(
      "lfh-bench pipeline: learner steps/min, GRPO, B=%d groups of K=%d, <=%d control steps, %d timed steps "
      "after %d; baseline lag 0 with 1 actor (same run)\n",
      o.groups, o.k, o.max_steps, o.steps, o.warmup);
  std::printf("%-7s %-4s | %10s %9s %11s %7s %6s %8s | %6s\n", "actors", "lag", "steps/min", "lag mean", "wait s/step",
              "waste", "busy", "busy min", "ratio");
  std::fflush(stdout);
  const Point base = measure(o, 1, 0, dir);
  for (int a : o.actors)
    for (int lag : o.lags) {
      if (shutdown::requested()) return 130;
      const Point p = a == 1 && lag == 0 ? base : measure(o, a, lag, dir);
      std::printf("%-7d %-4d | %10.2f %9.2f %11.2f %6.1f%% %5.0f%% %7.0f%% | %6.2f\n", a, lag, p.steps_per_min,
                  p.lag_mean, p.wait_s, 100 * p.waste, 100 * p.busy, 100 * p.busy_min,
                  p.steps_per_min / base.steps_per_min);
      std::fflush(stdout);
    }
  std::printf(
      "ratio = steps/min / (lag 0, 1 actor); waste = groups dropped as stale or unwanted / groups rolled; "
      "busy = the timed window's share the actors spent rolling groups (mean; min: the least busy actor); logs and "
      "metrics in %s\n",
      dir.c_str());
  return 0;
}

}  // namespace

void add_pipeline(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* c = app.add_subcommand("pipeline", "learner steps/min, lag 0 against lag 1, with N actors on demand");
  c->add_option("--actors", o->actors, "actor counts")->delimiter(',');
  c->add_option("--lags", o->lags, "max_version_lag values")->delimiter(',');
  c->add_option("--steps", o->steps, "timed learner steps per point");
  c->add_option("--warmup", o->warmup, "learner steps not timed");
  c->add_option("--groups", o->groups, "B, groups per step");
  c->add_option("--k", o->k, "rollouts per group");
  c->add_option("--max-steps", o->max_steps, "control steps per rollout, at most");
  c->add_option("--domain", o->domain, "DDS domain");
  c->add_option("--init", o->init, "the checkpoint the learner starts from");
  c->callback([o] {
    const int rc = run(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace lfh::bench
