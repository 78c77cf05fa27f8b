// lfh-eval: a frozen checkpoint on a task suite, in-process: N episodes per task from the
// suite's seeded initial states, mean action (no exploration noise), success per task and
// overall; with --baseline, the same for the baseline checkpoint and Gain = SR / SR_0 - 1.
// --states held-out takes the initial states after the suite's first initial_states, which an
// actor never trains on (it draws below initial_states): an evaluation that is not of states
// the policy was trained from.
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "actor/network_policy.hpp"
#include "actor/rollout.hpp"
#include "common/video.hpp"
#include "common/error.hpp"
#include "common/process.hpp"
#include "common/shutdown.hpp"

namespace {

using namespace lfh;

struct EvalResult {
  std::map<std::string, std::pair<int, int>> per_task;  // task id -> (successes, episodes)
  int successes = 0, episodes = 0;
  double rate() const { return episodes ? double(successes) / episodes : 0.0; }
};

EvalResult evaluate(const std::string& checkpoint, const std::string& device, const tasks::Suite& suite,
                    actor::EnvPool& pool, int episodes, bool explore, uint64_t seed, const std::string& video_dir,
                    bool held_out) {
  auto inference = policy::Inference::from_checkpoint(checkpoint, device);
  EvalResult r;
  const auto t0 = std::chrono::steady_clock::now();
  const int total = episodes * static_cast<int>(suite.tasks.size());
  for (const auto& task : suite.tasks) {
    auto& [ok, n] = r.per_task[task.id];
    for (int e = 0; e < episodes && !shutdown::requested(); ++e) {
      TrajectoryGroup g;
      const int init = held_out ? suite.initial_states + e : e % suite.initial_states;
      // No relabeler frames: nobody relabels an evaluation (the video is of the policy frames).
      pool.rollout(task, suite.initial_state(task, init),
                   actor::network_policy(*inference, task.instruction, seed + 1000003ull * e, explore),
                   actor::RolloutOptions{.relabel_every = 0}, g);
      const bool success = g.trajectories[0].success;
      ok += success;
      ++n;
      r.successes += success;
      ++r.episodes;
      if (!video_dir.empty() && e == 0)
        video::write_video(video_dir + "/" + task.id + ".mp4", g.trajectories[0],
                           {task.instruction, g.trajectories[0].termination});
    }
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    spdlog::info("{}: {}/{} ({:.0f} %) | {}/{} episodes, {:.0f} s, ETA {:.0f} s", task.id, ok, n,
                 100.0 * ok / std::max(1, n), r.episodes, total, el,
                 el / std::max(1, r.episodes) * (total - r.episodes));
  }
  return r;
}

nlohmann::ordered_json to_json(const EvalResult& r) {
  nlohmann::ordered_json j;
  j["success_rate"] = r.rate();
  j["episodes"] = r.episodes;
  for (const auto& [id, c] : r.per_task)
    j["tasks"][id] = {
        {"success_rate", c.second ? double(c.first) / c.second : 0.0}, {"successes", c.first}, {"episodes", c.second}};
  return j;
}

int body(int argc, char** argv) {
  CLI::App app{"lfh-eval: success rate of a frozen checkpoint on a task suite"};
  ProcessOptions po;
  add_process_options(app, po);
  std::string checkpoint, baseline, suite_name, out, video_dir;
  int episodes = 16;
  uint64_t seed = 1;
  bool explore = false;
  app.add_option("--checkpoint", checkpoint, "checkpoint to evaluate")->required();
  app.add_option("--baseline", baseline, "initial checkpoint: report Gain = SR / SR_0 - 1 against it");
  app.add_option("--suite", suite_name, "task suite: a name in tasks/suites or a YAML path")->required();
  app.add_option("--episodes", episodes, "episodes per task")->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "noise seed (with --explore)");
  app.add_flag("--explore", explore, "sample actions as the actors do instead of the mean action");
  app.add_option("--out", out, "write the result as JSON here");
  app.add_option("--video-dir", video_dir, "one captioned mp4 per task");
  std::string states = "training";
  app.add_option("--states", states,
                 "initial states: training (the suite's, which actors train from) or held-out (the ones after them)")
      ->check(CLI::IsMember({"training", "held-out"}));
  CLI11_PARSE(app, argc, argv);
  const bool held_out = states == "held-out";
  const Config config = start_process("eval", po);
  if (!video_dir.empty()) std::filesystem::create_directories(video_dir);

  const std::string suite_file = tasks::suite_path(suite_name);
  const actor::Tabletop scene = actor::load_tabletop(tasks::suite_scene(suite_file));
  actor::EnvSpec spec;
  spec.image_size = policy::Inference::from_checkpoint(checkpoint, config.actor.device)->image_size();
  actor::EnvPool pool(scene, spec, 1);
  const tasks::Suite suite = tasks::load_suite(suite_file, scene.scene.vocabulary());
  spdlog::info("evaluating {} on '{}': {} tasks x {} episodes, {} action, {} initial states", checkpoint, suite.name,
               suite.tasks.size(), episodes, explore ? "sampled" : "mean", states);
  nlohmann::ordered_json j;
  j["checkpoint"] = checkpoint;
  j["suite"] = suite.name;
  j["states"] = states;
  // The initial-state indices every task's episodes started from (an actor trains below
  // initial_states).
  j["initial_states"] = {
      {"first", held_out ? suite.initial_states : 0},
      {"last", held_out ? suite.initial_states + episodes - 1 : std::min(episodes, suite.initial_states) - 1},
      {"trained_below", suite.initial_states}};
  const EvalResult r =
      evaluate(checkpoint, config.actor.device, suite, pool, episodes, explore, seed, video_dir, held_out);
  j["result"] = to_json(r);
  std::printf("success %.3f (%d/%d) on %s\n", r.rate(), r.successes, r.episodes, suite.name.c_str());
  if (!baseline.empty()) {
    const EvalResult b = evaluate(baseline, config.actor.device, suite, pool, episodes, explore, seed, "", held_out);
    j["baseline"] = to_json(b);
    // Gain only where SR_0 is measurable at this number of episodes.
    if (b.successes > 0) {
      j["gain"] = r.rate() / b.rate() - 1.0;
      std::printf("baseline %.3f, gain %+.3f\n", b.rate(), r.rate() / b.rate() - 1.0);
    } else {
      j["gain"] = nullptr;
      std::printf("baseline %.3f (0 successes: gain undefined, compare success rates)\n", b.rate());
    }
  }
  if (!out.empty()) {
    std::ofstream f(out);
    f << j.dump(2) << "\n";
    if (!f) throw Error("lfh-eval: cannot write " + out);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-eval", body, argc, argv); }
