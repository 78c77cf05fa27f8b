#include "runner/train_run.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <thread>

#include "common/error.hpp"
#include "common/shutdown.hpp"
#include "runner/child.hpp"
#include "runner/console.hpp"

namespace lfh::runner {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool has_checkpoint(const fs::path& dir) {
  for (const fs::path& d : {dir, dir / "resume"}) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) continue;
    for (const auto& e : fs::directory_iterator(d, ec))
      if (e.path().filename().string().rfind("step_", 0) == 0) return true;
  }
  return false;
}

bool non_empty(const fs::path& f) {
  std::error_code ec;
  return fs::is_regular_file(f, ec) && fs::file_size(f, ec) > 0;
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The metrics file read as it grows: a line per learner step for the terminal.
class Progress {
 public:
  Progress(std::string path, std::string label, int steps)
      : path_(std::move(path)), label_(std::move(label)), steps_(steps) {
    std::error_code ec;
    offset_ = fs::exists(path_, ec) ? fs::file_size(path_, ec) : 0;  // an earlier attempt's lines stay out
  }
  void show() {
    std::ifstream in(path_);
    if (!in) return;
    in.seekg(static_cast<std::streamoff>(offset_));
    for (std::string line; std::getline(in, line);) {
      if (in.eof()) break;  // a line still being written: next time
      offset_ += line.size() + 1;
      try {
        const auto j = nlohmann::json::parse(line);
        auto num = [&](const char* k) { return j.contains(k) && j[k].is_number() ? j[k].get<double>() : NAN; };
        say(fmt::format("  {} step {}/{} | rollouts {} | success {:.2f} | kept {:.2f} | loss {:.4f}", label_,
                        j.value("step", 0), steps_, j.value("rollouts", 0), num("train_success"), num("groups_kept"),
                        num("loss")));
      } catch (const nlohmann::json::exception&) {
        say_warning(label_ + ": a metrics line that is not JSON: " + line.substr(0, 120));
      }
    }
  }

 private:
  std::string path_, label_;
  int steps_;
  uint64_t offset_ = 0;
};

// The last heartbeat of each role/id in the run's partition, by when it arrived here (clocks
// of other hosts are not compared with this one's).
class Heartbeats {
 public:
  Heartbeats(const Domain& d, const std::string& partition) : participant_(d, partition), reader_(participant_) {}
  void poll() {
    for (const Status& s : reader_.take(std::chrono::milliseconds(0), 256))
      last_[s.role + "/" + s.process_id] = {Clock::now(), s.state, s.pid};
  }
  struct Beat {
    Clock::time_point at;
    ProcessState state;
    int pid;
  };
  const Beat* last(const std::string& key) const {
    const auto it = last_.find(key);
    return it == last_.end() ? nullptr : &it->second;
  }

 private:
  Participant participant_;
  Reader<Status> reader_;
  std::map<std::string, Beat> last_;
};

// One supervised process and the heartbeat key ("role/id") it sends under.
struct Proc {
  std::unique_ptr<Child> child;
  std::string key;
};

class Supervisor {
 public:
  Supervisor(const Context& ctx, const Cell& cell)
      : s_(ctx.plan.supervision), label_(cell.label), beats_(*ctx.domain, partition(ctx.plan, cell)) {}
  ~Supervisor() { stop_all(); }

  void add(const std::string& key, std::unique_ptr<Child> child) {
    child->start();
    procs_.push_back({std::move(child), key});
  }
  // Back-off before the n-th restart: 1, 2, 4, ... s, at most restart_cap_s; interruptible.
  void back_off(int n) {
    const double d = std::min<double>(1 << std::min(n, 5), s_.restart_cap_s);
    const auto end = Clock::now() + std::chrono::duration<double>(d);
    while (Clock::now() < end && !shutdown::requested()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }

  // Restarts proc, or stops the run when it has had its restarts.
  void restart(Proc& p, const std::string& why, const std::function<void()>& before_start = {}) {
    const int n = p.child->restarts + 1;
    if (!s_.restart || n > s_.restart_max) {
      stop_all();
      throw Error(fmt::format("{}: {}{}; stopping the run. The end of {}:\n{}", label_, why,
                              s_.restart ? fmt::format(" (restarted {} times already)", p.child->restarts) : "",
                              p.child->log(), tail_lines(p.child->log(), 5)));
    }
    say_warning(fmt::format("{}: {}; starting it again in {:.0f} s (restart {} of {})", label_, why,
                            std::min<double>(1 << std::min(n, 5), s_.restart_cap_s), n, s_.restart_max));
    std::ofstream(p.child->log(), std::ios::app) << "--- lfh-experiment: " << why << "; restart " << n << "\n";
    back_off(n);
    if (shutdown::requested()) return;
    if (before_start) before_start();
    p.child->start();
    p.child->restarts = n;
  }

  // Checks every process once: exits and silences. Returns true once the learner ended with 0.
  bool check(const std::function<void()>& learner_restart) {
    beats_.poll();
    for (size_t i = 0; i < procs_.size(); ++i) {
      Proc& p = procs_[i];
      const bool is_learner = i + 1 == procs_.size();
      if (const auto code = p.child->exit_code()) {
        if (is_learner && *code == 0) return true;
        restart(p, fmt::format("{} exited with code {}", p.child->name(), *code),
                is_learner ? learner_restart : std::function<void()>{});
        continue;
      }
      const Heartbeats::Beat* b = beats_.last(p.key);
      const bool heard = b && b->at > p.child->started() && b->pid == p.child->pid();
      const double silent = heard ? seconds_since(b->at) : seconds_since(p.child->started());
      // A process gets stale_s after its last heartbeat, and a minute more for its first
      // (libtorch and the scene load before the first one).
      if (silent <= s_.stale_s + (heard ? 0 : 60) || (heard && b->state == ProcessState::Stopped)) continue;
      const std::string what =
          heard ? fmt::format("stale: {} (pid {}) sent its last heartbeat {:.1f} s ago (limit {:.0f} s)", p.key,
                              p.child->pid(), silent, s_.stale_s)
                : fmt::format("stale: {} (pid {}) sent no heartbeat in the {:.0f} s since it started", p.key,
                              p.child->pid(), silent);
      // Killed either way: a hung process must not hang the stop of the run.
      p.child->signal(SIGKILL);
      p.child->wait(std::chrono::seconds(10));
      restart(p, what + (s_.restart ? ", killed" : ""), is_learner ? learner_restart : std::function<void()>{});
    }
    return false;
  }

  // The learner first (it checkpoints and publishes its last weights while the others run).
  void stop_all() {
    const auto grace = std::chrono::milliseconds(static_cast<int64_t>(s_.stop_s * 1000));
    for (auto it = procs_.rbegin(); it != procs_.rend(); ++it) it->child->stop(grace);
  }

 private:
  const Supervision& s_;
  std::string label_;
  Heartbeats beats_;
  std::vector<Proc> procs_;
};

}  // namespace

int steps_done(const std::string& metrics) {
  std::ifstream in(metrics);
  int n = 0;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) ++n;
  return n;
}

void train_run(const Context& ctx, const Cell& cell, const std::string& init) {
  const fs::path rdir = fs::path(ctx.run_dir) / cell.label;
  fs::create_directories(rdir / "logs");
  FileLock lock((rdir / ".lock").string());
  const Config cfg = run_config(ctx.plan, cell);
  const int steps = static_cast<int>(cfg.learner.steps);
  const std::string metrics = (rdir / "metrics.jsonl").string();
  const int done = steps_done(metrics);
  if (done >= steps) {
    say(fmt::format("{} already has {} steps", cell.label, done));
    return;
  }
  // One run, one build: steps of another build's code after these would be a second run under
  // the first one's name (and its pairing with the other methods' runs would mix builds).
  const fs::path build_file = rdir / "build.json";
  const bool started = has_checkpoint(rdir / "checkpoints") || non_empty(metrics);
  if (started && non_empty(build_file)) {
    std::string had;
    try {
      had = nlohmann::json::parse(std::ifstream(build_file)).value("build", "");
    } catch (const nlohmann::json::exception& e) {
      throw Error(build_file.string() + ": not JSON (" + e.what() + ")");
    }
    if (!ctx.build.empty() && had != ctx.build)
      throw Error(
          fmt::format("{} was trained to step {} by build {}; these binaries are build {}: continuing it would mix two "
                      "builds in one run. Finish it with that build's binaries (LFH_BIN), or move the run folder away",
                      cell.label, done, had, ctx.build));
  }
  if (!ctx.build.empty()) {
    nlohmann::json b = {{"build", ctx.build}, {"bin", ctx.bin}};
    std::ofstream(build_file) << b.dump(2) << "\n";
  }
  if (has_checkpoint(rdir / "checkpoints"))
    say(fmt::format("{} resumed from its newest checkpoint ({} steps in its metrics)", cell.label, done));
  const std::string config = (rdir / "config.yaml").string();
  std::ofstream(config) << dump_config(cfg);
  say(fmt::format("training {} (partition {}); progress:", cell.label, cfg.experiment));

  const std::vector<std::string> env = ctx.env();
  const std::string video_every = std::to_string(ctx.plan.video_every);
  Supervisor sup(ctx, cell);
  if (uses_hindsight(cfg.learner)) {
    std::vector<std::string> argv = {ctx.tool("lfh-relabeler"), "--config", config};
    if (ctx.plan.video_every > 0)
      argv.insert(argv.end(), {"--video-every", video_every, "--video-dir", (rdir / "hindsight_videos").string()});
    sup.add("relabeler/0",
            std::make_unique<Child>("lfh-relabeler", argv, (rdir / "logs" / "relabeler.log").string(), env));
  }
  {
    std::vector<std::string> argv = {ctx.tool("lfh-actor"), "--config", config};
    if (ctx.plan.video_every > 0)
      argv.insert(argv.end(), {"--video-every", video_every, "--video-dir", (rdir / "videos").string()});
    sup.add("actor/0", std::make_unique<Child>("lfh-actor", argv, (rdir / "logs" / "actor.log").string(), env));
  }
  // A run with a checkpoint continues; one stopped before its first has nothing to resume, and
  // the learner refuses a fresh start over its metrics unless told to move them aside.
  auto learner_argv = [&] {
    std::vector<std::string> argv = {
        ctx.tool("lfh-learner"),         "--config",  config, "train", "--init", init, "--checkpoint-dir",
        (rdir / "checkpoints").string(), "--metrics", metrics};
    if (has_checkpoint(rdir / "checkpoints"))
      argv.push_back("--resume");
    else if (non_empty(metrics) || non_empty(rdir / "eval.jsonl"))
      argv.push_back("--force-new");
    return argv;
  };
  Progress progress(metrics, cell.label, steps);
  auto learner = std::make_unique<Child>("lfh-learner", learner_argv(), (rdir / "logs" / "learner.log").string(), env);
  Child* l = learner.get();
  sup.add("learner/learner0", std::move(learner));  // (the learner heartbeats as learner<id>)
  // A learner started again resumes: its command is made again from what is on disk.
  const auto relaunch = [&] { l->set_argv(learner_argv()); };
  for (;;) {
    progress.show();
    if (shutdown::requested()) {
      sup.stop_all();
      progress.show();
      throw Interrupted{};
    }
    if (sup.check(relaunch)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  sup.stop_all();
  progress.show();
}

}  // namespace lfh::runner
