#include "runner/stages.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <thread>

#include "common/error.hpp"
#include "common/shutdown.hpp"
#include "runner/child.hpp"
#include "runner/console.hpp"

namespace lfh::runner {
namespace {

namespace fs = std::filesystem;

bool is_checkpoint(const fs::path& d) { return fs::is_regular_file(d / "step_000000" / "meta.json"); }

int count_lines_with(const std::string& path, const std::string& text) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.find(text) != std::string::npos;
  return n;
}

std::string logs(const Context& ctx, const std::string& name) { return ctx.run_dir + "/logs/" + name; }

void check_code(int code, const Child& c, const std::string& what) {
  if (code != 0)
    throw Error(fmt::format("{} exited with code {}; the end of {}:\n{}", what, code, c.log(), tail_lines(c.log(), 5)));
}

// Scripted demonstrations of `suite` through lfh-record into `out` (K = 1), unless it exists; a
// count on the terminal every hundred groups.
void record_demos(const Context& ctx, const std::string& out, const std::string& suite, int groups,
                  const std::vector<std::string>& actor_extra) {
  FileLock lock(ctx.run_dir + "/.demos.lock");
  if (fs::exists(out) && fs::file_size(out) > 0) return;
  say(fmt::format("recording {} scripted demonstration group(s) on '{}'", groups, suite));
  const std::string part = ctx.plan.experiment + ".demos";
  Child record("lfh-record",
               {ctx.tool("lfh-record"), "--config", ctx.config, "--experiment", part, "-o", out + ".part", "--topics",
                "TrajectoryGroup", "--count", std::to_string(groups)},
               logs(ctx, "record.log"), ctx.env());
  record.start();
  const std::string log = logs(ctx, "demos-actor.log");
  const int before = count_lines_with(log, "] group ");
  std::vector<std::string> argv = {ctx.tool("lfh-actor"),
                                   "--config",
                                   ctx.config,
                                   "--experiment",
                                   part,
                                   "--demos",
                                   "--suite",
                                   suite,
                                   "--k",
                                   "1",
                                   "--groups",
                                   std::to_string(groups),
                                   "--seed",
                                   std::to_string(ctx.plan.demos.seed)};
  argv.insert(argv.end(), actor_extra.begin(), actor_extra.end());
  Child actor("lfh-actor (demonstrations)", argv, log, ctx.env());
  actor.start();
  int shown = 0;
  auto show = [&] {
    const int c = count_lines_with(log, "] group ") - before;
    for (int h = shown - shown % 100 + 100; h <= c && h < groups; h += 100)
      say(fmt::format("  demonstrations {}/{}", h, groups));
    if (c >= groups && shown < groups) say(fmt::format("  demonstrations {}/{}", groups, groups));
    shown = c;
  };
  for (;;) {
    if (shutdown::requested()) {
      actor.stop(std::chrono::seconds(30));
      record.stop(std::chrono::seconds(30));
      throw Interrupted{};
    }
    if (!actor.running()) break;
    show();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  show();
  check_code(*actor.exit_code(), actor, "the demonstrations' lfh-actor");
  check_code(run_to_end(record, ctx.plan.supervision.stop_s), record, "lfh-record of the demonstrations");
  fs::rename(out + ".part", out);
}

// Behaviour cloning of `demos` into the checkpoint `out`, unless it exists.
void sft(const Context& ctx, const std::string& demos, const std::string& out) {
  FileLock lock(ctx.run_dir + "/.sft.lock");
  if (is_checkpoint(out)) return;
  const std::string log = logs(ctx, "sft.log");
  say("behaviour cloning (progress in " + log + ")");
  Child c("lfh-learner sft", {ctx.tool("lfh-learner"), "--config", ctx.config, "sft", "--demos", demos, "--out", out},
          log, ctx.env());
  c.start();
  check_code(run_to_end(c, ctx.plan.supervision.stop_s), c, "lfh-learner sft");
}

std::string scratch_init(const Context& ctx, int seed) {
  const std::string scene = ctx.run_dir + "/scene.mcap";
  record_demos(ctx, scene, ctx.plan.suites.front(), 1, {});
  const std::string out = ctx.run_dir + "/init_seed" + std::to_string(seed);
  FileLock lock(ctx.run_dir + "/.init.lock");
  if (is_checkpoint(out)) return out;
  Child c("lfh-learner init",
          {ctx.tool("lfh-learner"), "--config", ctx.config, "init", "--scene-from", scene, "--seed",
           std::to_string(seed), "--out", out},
          logs(ctx, "init.log"), ctx.env());
  c.start();
  check_code(run_to_end(c, ctx.plan.supervision.stop_s), c, "lfh-learner init");
  return out;
}

}  // namespace

int run_to_end(Child& child, double stop_s) {
  for (;;) {
    if (const auto code = child.wait(std::chrono::milliseconds(200))) return *code;
    if (shutdown::requested()) {
      child.stop(std::chrono::milliseconds(static_cast<int64_t>(stop_s * 1000)));
      throw Interrupted{};
    }
  }
}

std::string prepare_init(const Context& ctx, int seed) {
  switch (ctx.plan.init) {
    case InitKind::Checkpoint:
      return ctx.plan.checkpoint;
    case InitKind::Scratch:
      return scratch_init(ctx, seed);
    case InitKind::Sft:
      break;
  }
  const std::string demos = ctx.run_dir + "/demos.mcap", out = ctx.run_dir + "/sft";
  const std::string& suite = ctx.plan.demos.suite;
  record_demos(ctx, demos, suite, ctx.plan.demos.groups,
               {"--video-every", "100", "--video-dir", ctx.run_dir + "/videos/demos"});
  sft(ctx, demos, out);
  if (ctx.plan.evaluate)
    evaluate(ctx, out, suite, ctx.run_dir + "/eval/sft_" + fs::path(suite).stem().string() + ".json",
             logs(ctx, "eval-sft.log"),
             {"--video-dir", ctx.run_dir + "/videos/sft_" + fs::path(suite).stem().string()});
  return out;
}

void evaluate(const Context& ctx, const std::string& checkpoint, const std::string& suite, const std::string& out,
              const std::string& log, const std::vector<std::string>& extra, int episodes) {
  if (episodes <= 0) episodes = ctx.plan.eval_episodes;
  fs::create_directories(fs::path(out).parent_path());
  FileLock lock((fs::path(out).parent_path() / ".lock").string());
  const std::string want = fs::path(suite).stem().string();
  if (fs::exists(out) && fs::file_size(out) > 0) {
    std::string had = "?", states = "?";
    try {
      const auto j = nlohmann::json::parse(std::ifstream(out));
      had = j.value("suite", "?");
      states = j.value("states", "training");  // (lfh-eval before --states: the suite's)
    } catch (const nlohmann::json::exception&) {
    }
    if (had != want)
      throw Error(out + " is an evaluation on '" + had + "', not on '" + suite +
                  "': move it away or use another experiment");
    if (states != ctx.plan.eval_states)
      throw Error(out + " is an evaluation from " + states + " initial states, and the plan's are " +
                  ctx.plan.eval_states + " (eval_states): move it away or use another experiment");
    return;
  }
  say(fmt::format("evaluating {} on '{}' ({} episodes per task)", checkpoint, suite, episodes));
  std::vector<std::string> argv = {
      ctx.tool("lfh-eval"),     "--checkpoint", checkpoint,           "--suite", suite,        "--episodes",
      std::to_string(episodes), "--states",     ctx.plan.eval_states, "--out",   out + ".part"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const std::string result = out + ".out";
  Child c("lfh-eval", argv, log, ctx.env(), result);
  c.start();
  const int code = run_to_end(c, ctx.plan.supervision.stop_s);
  std::ifstream in(result);
  for (std::string line; std::getline(in, line);) say("  " + line);  // "success 0.250 (6/24) on SUITE"
  fs::remove(result);
  check_code(code, c, "lfh-eval of " + checkpoint);
  fs::rename(out + ".part", out);
}

void evaluate_init(const Context& ctx, const std::string& suite, int seed) {
  // (one initial policy for every seed but from scratch)
  const std::string init = ctx.plan.init == InitKind::Scratch ? ctx.inits.at(seed) : ctx.inits.begin()->second;
  const std::string name = ctx.plan.init == InitKind::Scratch ? "init_seed" + std::to_string(seed) : "init";
  evaluate(ctx, init, suite, ctx.run_dir + "/" + suite + "/eval/" + name + ".json", logs(ctx, "eval-init.log"));
  if (!ctx.plan.retention.empty())
    evaluate(ctx, init, ctx.plan.retention, ctx.run_dir + "/" + suite + "/eval/retain/" + name + ".json",
             logs(ctx, "eval-init.log"), {}, ctx.plan.retention_episodes);
}

void evaluate_checkpoints(const Context& ctx, const Cell& cell) {
  const fs::path rdir = fs::path(ctx.run_dir) / cell.label;
  std::vector<fs::path> cks;
  std::error_code ec;
  if (fs::is_directory(rdir / "checkpoints", ec))
    for (const auto& e : fs::directory_iterator(rdir / "checkpoints"))
      if (e.path().filename().string().rfind("step_", 0) == 0 && fs::is_regular_file(e.path() / "meta.json"))
        cks.push_back(e.path());
  std::sort(cks.begin(), cks.end());
  for (const auto& ck : cks) {
    const std::string name = ck.filename().string() + ".json", log = (rdir / "logs" / "eval.log").string();
    evaluate(ctx, ck.string(), cell.suite, (rdir / "eval" / name).string(), log);
    if (!ctx.plan.retention.empty())
      evaluate(ctx, ck.string(), ctx.plan.retention, (rdir / "eval" / "retain" / name).string(), log, {},
               ctx.plan.retention_episodes);
  }
}

void report(const Context& ctx, const std::string& suite) {
  const fs::path dir = fs::path(ctx.run_dir) / suite;
  fs::create_directories(dir);
  FileLock lock((dir / ".report.lock").string());
  std::vector<std::string> argv = {ctx.tool("lfh-compare"), "--run-dir", ctx.run_dir, "--suite", suite, "--methods"};
  for (const auto& m : ctx.plan.methods) argv.push_back(m.name);
  const std::string out = (dir / "report.txt").string();
  Child c("lfh-compare", argv, logs(ctx, "report.log"), ctx.env(), out);
  c.start();
  const int code = run_to_end(c, ctx.plan.supervision.stop_s);
  check_code(code, c, "lfh-compare (the report of " + suite + ")");
  std::ifstream in(out);
  for (std::string line; std::getline(in, line);) std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

}  // namespace lfh::runner
