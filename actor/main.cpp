// lfh-actor: rolls out groups of K episodes per instruction of a task suite and publishes them
// as TrajectoryGroups. `--demos` runs the scripted experts (kind DEMO, for SFT recordings).
#include <spdlog/spdlog.h>

#include <filesystem>
#include <random>

#include "actor/rollout.hpp"
#include "actor/video.hpp"
#include "common/dds.hpp"
#include "common/error.hpp"
#include "common/heartbeat.hpp"
#include "common/process.hpp"
#include "common/shutdown.hpp"
#include "common/topics.hpp"

namespace {

using namespace lfh;
using namespace std::chrono_literals;

struct ActorOptions {
  std::string suite = "train";
  int k = 8;
  int groups = 0;  // 0: until interrupted
  bool demos = false;
  uint64_t seed = 1;
  int image_size = 64;
  int video_every = 0;  // groups between videos (0: none)
  std::string video_dir;
  int wait_readers = 1;
};

std::string suite_path(const std::string& s) {
  if (std::filesystem::exists(s)) return s;
  return std::string(LFH_TASKS_DIR) + "/suites/" + s + ".yaml";
}

int body(int argc, char** argv) {
  CLI::App app{"lfh-actor: roll out task groups and publish them as TrajectoryGroups"};
  ProcessOptions po;
  add_process_options(app, po);
  ActorOptions o;
  app.add_option("--suite", o.suite, "task suite: a name in actor/tasks/suites or a YAML path");
  app.add_option("--k", o.k, "rollouts per group (one initial state, one instruction)")->check(CLI::Range(1, 64));
  app.add_option("--groups", o.groups, "stop after this many groups (0: until SIGINT/SIGTERM)");
  app.add_flag("--demos", o.demos, "run the scripted experts and publish DEMO groups");
  app.add_option("--seed", o.seed, "seeds task and initial-state choice");
  app.add_option("--image-size", o.image_size, "policy frame size")->check(CLI::Range(16, 256));
  app.add_option("--video-every", o.video_every, "write an mp4 of trajectory 0 every N groups");
  app.add_option("--video-dir", o.video_dir, "where the videos go (default runs/<experiment>/videos)");
  app.add_option("--wait-readers", o.wait_readers, "TrajectoryGroup readers to wait for before the first group");
  CLI11_PARSE(app, argc, argv);

  const Config config = start_process("actor", po);
  if (!o.demos)
    throw Error("lfh-actor: policy rollouts need the policy network, which this build does not have yet; "
                "--demos runs the scripted experts");
  const std::string actor_id = "actor" + po.id;

  auto model = std::make_shared<const sim::Model>(std::string(LFH_SIM_ASSETS) + "/tabletop.xml");
  const auto thresholds = tasks::load_thresholds(std::string(LFH_TASKS_DIR) + "/predicates.yaml");
  actor::EnvSpec spec;
  spec.image_size = o.image_size;
  actor::EnvPool pool(model, spec, thresholds, o.k);
  const tasks::Suite suite = tasks::load_suite(suite_path(o.suite), pool.env(0).vocabulary());
  tasks::check_layout(suite, actor::Env::footprints());
  const actor::BatchPolicy policy = actor::expert_policy(o.k, spec.controller);
  if (o.video_dir.empty()) o.video_dir = "runs/" + config.experiment + "/videos";
  if (o.video_every > 0) std::filesystem::create_directories(o.video_dir);

  Domain domain(config.transport);
  Participant participant(domain, config.experiment);
  Heartbeat heartbeat(participant, config.experiment, "actor", po.id);
  Writer<TrajectoryGroup> writer(participant);
  heartbeat.set_state(ProcessState::Waiting);
  for (int waited = 0; o.wait_readers > 0 && !writer.wait_for_readers(o.wait_readers, 1s);) {
    if (shutdown::requested()) return 0;
    if (++waited % 5 == 0)
      spdlog::info("waiting for {} reader(s) of lfh/TrajectoryGroup in experiment '{}' ({} s)", o.wait_readers,
                   config.experiment, waited);
  }
  heartbeat.set_state(ProcessState::Running);
  spdlog::info("{} groups of K={} from suite '{}' ({} tasks), {}", o.groups ? std::to_string(o.groups) : "unbounded",
               o.k, suite.name, suite.tasks.size(), o.demos ? "scripted experts" : "policy");

  std::mt19937_64 rng(o.seed);
  int successes = 0, episodes = 0;
  for (int g = 0; (o.groups == 0 || g < o.groups) && !shutdown::requested(); ++g) {
    const tasks::Task& task = suite.tasks[rng() % suite.tasks.size()];
    const int init = static_cast<int>(rng() % static_cast<uint64_t>(suite.initial_states));
    const auto t0 = std::chrono::steady_clock::now();
    TrajectoryGroup group;
    group.experiment = config.experiment;
    group.group_id = actor_id + "-" + std::to_string(o.seed) + "-" + std::to_string(g);
    group.kind = o.demos ? GroupKind::Demo : GroupKind::Train;
    group.actor_id = actor_id;
    group.policy_version = 0;
    group.task_id = suite.name + "/" + task.id;
    group.instruction = task.instruction;
    group.seed = static_cast<uint64_t>(init);
    pool.rollout(task, suite.initial_state(task, init), policy, {}, group);
    group.created_ns = dds_time();
    writer.write(group);

    int ok = 0, steps = 0;
    for (const auto& t : group.trajectories) {
      ok += t.success;
      steps += static_cast<int>(t.steps.size());
    }
    successes += ok;
    episodes += o.k;
    heartbeat.set_counter("groups", g + 1);
    heartbeat.set_counter("episodes", episodes);
    heartbeat.set_counter("success_rate", double(successes) / episodes);
    spdlog::info("group {} {}: {}/{} succeeded, {} steps, {:.1f} s, {:.1f} MB", g, group.task_id, ok, o.k, steps,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                 payload_bytes(group) / 1e6);
    if (o.video_every > 0 && g % o.video_every == 0) {
      const std::string path = o.video_dir + "/" + group.group_id + ".mp4";
      const auto& t = group.trajectories[0];
      actor::write_video(path, t, {task.instruction, t.termination});
    }
  }
  heartbeat.set_state(ProcessState::Stopping);
  dds_wait_for_acks(writer.handle(), DDS_SECS(30));
  spdlog::info("done: {} episodes, {} succeeded", episodes, successes);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-actor", body, argc, argv); }
