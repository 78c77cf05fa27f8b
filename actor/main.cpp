// lfh-actor: rolls out groups of K episodes per instruction of a task suite and publishes them
// as TrajectoryGroups. The policy comes from the learner's PolicyWeights (the actor waits for
// the first, then rolls `groups_per_version` groups per version: lag 0), or from a frozen
// checkpoint (--checkpoint). `--demos` runs the scripted experts (kind DEMO, for SFT
// recordings); `--eval` rolls the mean action (kind EVAL, never trained on).
#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>
#include <random>

#include "actor/learner_verdict.hpp"
#include "actor/network_policy.hpp"
#include "actor/policy_source.hpp"
#include "actor/rollout.hpp"
#include "actor/work_queue.hpp"
#include "common/video.hpp"
#include "common/dds.hpp"
#include "common/error.hpp"
#include "common/heartbeat.hpp"
#include "common/peer_watch.hpp"
#include "common/process.hpp"
#include "common/shutdown.hpp"
#include "common/topics.hpp"
#include "common/work.hpp"

namespace {

using namespace lfh;
using namespace std::chrono_literals;

// The command line's own options, and (from the config, never defaulted here) the settings the
// loop reads often.
struct ActorOptions {
  std::string suite;  // actor.suite
  int k = 0;          // actor.k
  int groups = 0;     // 0: until interrupted
  bool demos = false;
  double demo_noise = 0;
  bool eval = false;
  std::string checkpoint;
  std::string device = "cpu";  // actor.device
  int groups_per_version = 0;  // actor.groups_per_version
  int eval_every = 0;          // with --eval and the learner's weights: evaluate every M-th version only
  uint64_t seed = 0;           // actor.seed
  int image_size = 0;          // policy.image_size
  int video_every = 0;         // groups between videos (0: none)
  std::string video_dir;
  int wait_readers = 1;
};

// Demand mode: the next draw the learner gives this actor, once weights of at least its
// version are here. Nullopt on shutdown. Time with an order that holds no draw for this actor
// is idle (more actors than a step has draws): the heartbeat's idle_s counts it, and the log
// says it every 30 s of it.
std::optional<actor::Job> next_job(actor::WorkQueue& queue, actor::PolicySource& source, actor::LearnerVerdict& verdict,
                                   Heartbeat& heartbeat, double& idle_s) {
  const auto t0 = std::chrono::steady_clock::now();
  auto last_log = t0, last = t0;
  double idle_here = 0;
  for (;;) {
    source.take(0ms);
    const auto job = queue.next();
    const auto now = std::chrono::steady_clock::now();
    if (!job && queue.has_order()) {
      const double dt = std::chrono::duration<double>(now - last).count();
      idle_s += dt;
      idle_here += dt;
      heartbeat.set_counter("idle_s", idle_s);
      if (idle_here >= 30) {
        spdlog::info(
            "idle for {:.0f} s: the learner's orders hold no draw for this actor (more actors on demand "
            "than a step has draws)",
            idle_here);
        idle_here = 0;
      }
    }
    last = now;
    if (job && source.has_version(job->min_version, job->learner_started_ns)) return job;
    if (shutdown::requested()) return std::nullopt;
    queue.poll(100ms);
    source.take(100ms);
    verdict.check();  // a refused actor waits for no draw; a learner gone silent is said
    if (std::chrono::steady_clock::now() - last_log > 5s) {
      last_log = std::chrono::steady_clock::now();
      const double waited = std::chrono::duration<double>(last_log - t0).count();
      if (!queue.has_order())
        spdlog::info(
            "waiting for the learner's first WorkOrder (is lfh-learner running with actor.work: demand?) "
            "({:.0f} s)",
            waited);
      else if (job)
        spdlog::info("draw {} of step {} needs policy version {} or newer; waiting for it ({:.0f} s)", job->draw,
                     job->step, job->min_version, waited);
      else
        spdlog::debug("no draw of the current order is this actor's; waiting ({:.0f} s)", waited);
    }
  }
}

int body(int argc, char** argv) {
  CLI::App app{"lfh-actor: roll out task groups and publish them as TrajectoryGroups"};
  ProcessOptions po;
  add_process_options(app, po);
  ActorOptions o;
  add_config_flag(app, po, "--suite", "actor.suite", "task suite: a name in tasks/suites or a YAML path");
  add_config_flag(app, po, "--k", "actor.k", "rollouts per group (one initial state, one instruction)");
  app.add_option("--groups", o.groups, "stop after this many groups (0: until SIGINT/SIGTERM)");
  app.add_flag("--demos", o.demos, "run the scripted experts and publish DEMO groups");
  app.add_option("--demo-noise", o.demo_noise,
                 "with --demos: std of the noise added to the executed expert motion (the expert's action is recorded)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--eval", o.eval, "roll the mean action (no exploration noise) and publish EVAL groups");
  app.add_option("--checkpoint", o.checkpoint, "run this frozen checkpoint instead of the learner's weights");
  app.add_option("--eval-every", o.eval_every,
                 "with --eval: evaluate every M-th policy version, the same episodes each time (task i mod tasks, "
                 "initial state i / tasks), groups-per-version groups of it")
      ->check(CLI::NonNegativeNumber);
  add_config_flag(app, po, "--groups-per-version", "actor.groups_per_version",
                  "groups rolled per policy version before waiting for the next");
  add_config_flag(app, po, "--seed", "actor.seed", "seeds task, initial-state and exploration-noise choice");
  add_config_flag(app, po, "--image-size", "policy.image_size", "policy frame size");
  app.add_option("--video-every", o.video_every, "write an mp4 of trajectory 0 every N groups");
  app.add_option("--video-dir", o.video_dir, "where the videos go (default runs/<experiment>/videos)");
  app.add_option("--wait-readers", o.wait_readers, "TrajectoryGroup readers to wait for before the first group");
  CLI11_PARSE(app, argc, argv);

  const Config config = start_process("actor", po);
  o.suite = config.actor.suite;
  o.k = config.actor.k;
  o.seed = config.actor.seed;
  o.device = config.actor.device;
  o.image_size = config.policy.image_size;
  o.groups_per_version = config.actor.groups_per_version;
  if (!o.demos && !o.eval && o.k < 2)
    throw Error("lfh-actor: actor.k is " + std::to_string(o.k) +
                ": a training group needs K >= 2 rollouts (GRPO learns "
                "from the spread of rewards within a group; --demos and --eval take K = 1)");
  if (o.demos && (o.eval || !o.checkpoint.empty()))
    throw Error("lfh-actor: --demos runs the scripted experts; it takes neither --eval nor --checkpoint");
  if (o.eval_every > 0 && (!o.eval || !o.checkpoint.empty()))
    throw Error("lfh-actor: --eval-every evaluates the learner's versions: it needs --eval and no --checkpoint");
  const std::string actor_id = "actor" + po.id;

  const std::string suite_file = tasks::suite_path(o.suite);
  const actor::Tabletop scene = actor::load_tabletop(tasks::suite_scene(suite_file));
  actor::EnvSpec spec;
  spec.image_size = o.image_size;
  // The dense baseline's reward trains; evaluations and demonstrations count successes only.
  spec.progress_reward = config.actor.reward == "progress" && !o.eval && !o.demos;
  actor::EnvPool pool(scene, spec, o.k);
  tasks::Suite suite = tasks::load_suite(suite_file, scene.scene.vocabulary());
  tasks::check_layout(suite, scene.scene.footprints);
  // Relabeler frames only where a relabeler may read them: EVAL groups are never relabeled.
  actor::RolloutOptions rollout_options;
  rollout_options.relabel_every = o.eval ? 0 : config.actor.relabel_every;
  // The cap is a rollout budget for the policy. Demonstrations always run the suite's length: a
  // plan cut short (a placement needs ~55 steps) would teach SFT to stop halfway.
  if (config.actor.max_steps > 0 && !o.demos)
    for (auto& t : suite.tasks) t.max_steps = config.actor.max_steps;
  if (o.video_dir.empty()) o.video_dir = "runs/" + config.experiment + "/videos";
  if (o.video_every > 0) std::filesystem::create_directories(o.video_dir);

  Domain domain(config.transport);
  Participant participant(domain, config.experiment);
  Heartbeat heartbeat(participant, config.experiment, "actor", po.id);
  refuse_second_copy(participant, "actor", po.id);
  Writer<TrajectoryGroup> writer(participant);
  actor::LearnerVerdict verdict(participant, actor_id);
  std::vector<Setting> settings;  // what every group is rolled under, for the learner to check
  for (const auto& [k, v] : actor_shared_settings(config, false)) settings.push_back({k, v});
  std::unique_ptr<actor::PolicySource> source;
  if (!o.demos) {
    actor::PolicySourceOptions so{o.device, o.checkpoint, o.groups_per_version, o.eval_every, {}};
    if (!o.eval) so.while_waiting = [&verdict] { verdict.check(); };  // a refused actor waits for no version
    source = std::make_unique<actor::PolicySource>(participant, heartbeat, so, config.experiment);
  }
  // Demand applies to the training actors on the learner's weights; evaluation, demonstration
  // and frozen-checkpoint actors of the same experiment roll on their own.
  std::unique_ptr<actor::WorkQueue> queue;
  if (config.actor.work == "demand" && !o.demos && !o.eval && o.checkpoint.empty()) {
    queue = std::make_unique<actor::WorkQueue>(participant, config.experiment, actor_id);
    heartbeat.set_counter("work_demand", 1);  // how the learner tells a training actor
    spdlog::info("actor.work: demand: rolling the draws the learner's WorkOrders give {}", actor_id);
  }
  if (source && !o.checkpoint.empty() && source->inference().image_size() != o.image_size)
    throw Error("lfh-actor: checkpoint " + o.checkpoint + " takes " + std::to_string(source->inference().image_size()) +
                " px frames, the actor renders " + std::to_string(o.image_size));
  heartbeat.set_state(ProcessState::Waiting);
  for (int waited = 0; o.wait_readers > 0 && !writer.wait_for_readers(o.wait_readers, 1s);) {
    if (shutdown::requested()) return 0;
    if (++waited % 5 == 0)
      spdlog::info("waiting for {} reader(s) of lfh/TrajectoryGroup in experiment '{}' ({} s)", o.wait_readers,
                   config.experiment, waited);
  }
  const char* what = o.demos ? "scripted experts" : o.eval ? "policy, mean action" : "policy, sampled actions";
  spdlog::info("{} groups of K={} from suite '{}' ({} tasks), {}", o.groups ? std::to_string(o.groups) : "unbounded",
               o.k, suite.name, suite.tasks.size(), what);

  std::mt19937_64 rng(o.seed);
  int successes = 0, episodes = 0, g = 0;
  double idle_s = 0;  // demand mode: waiting with no draw of the current order
  for (; (o.groups == 0 || g < o.groups) && !shutdown::requested(); ++g) {
    const tasks::Task* task = nullptr;
    int init = 0;
    uint64_t noise_seed = 0;
    std::optional<actor::Job> job;
    heartbeat.set_state(ProcessState::Waiting);
    if (!o.demos && !o.eval) verdict.check();
    if (queue) {
      job = next_job(*queue, *source, verdict, heartbeat, idle_s);
      if (!job) break;
      const work::Draw d = work::draw(o.seed, job->draw, suite.tasks.size(), suite.initial_states);
      task = &suite.tasks[d.task];
      init = d.initial_state;
      noise_seed = d.noise_seed;
    } else {
      // One draw per shard: this actor rolls its own, the others' are theirs (the same seed in
      // every actor of the experiment makes the draws the same sequence everywhere).
      for (int skip = 0; skip < config.actor.shard_index; ++skip) rng.discard(3);
      task = &suite.tasks[rng() % suite.tasks.size()];
      init = static_cast<int>(rng() % static_cast<uint64_t>(suite.initial_states));
      noise_seed = rng();
      for (int skip = config.actor.shard_index + 1; skip < config.actor.shard_count; ++skip) rng.discard(3);
      if (source && !source->ready()) break;
    }
    heartbeat.set_state(ProcessState::Running);
    if (o.eval_every > 0) {  // every evaluated version sees the same episodes
      const int i = source->used();
      const int n = static_cast<int>(suite.tasks.size());
      task = &suite.tasks[i % n];
      init = (i / n) % suite.initial_states;
    }
    const auto t0 = std::chrono::steady_clock::now();
    TrajectoryGroup group;
    group.experiment = config.experiment;
    // Unique across restarts of the same command: a restarted actor rolls the learner's newer
    // version, and within a version the index counts that version's groups. Deterministic, so
    // the relabels seeded by group_id repeat with the run.
    const uint64_t version = source ? source->inference().version() : 0;
    group.group_id = job ? work::group_id(actor_id, o.seed, version, job->draw)
                         : actor_id + "-s" + std::to_string(o.seed) + "-v" + std::to_string(version) + "-" +
                               std::to_string(source ? source->used() : g);
    group.kind = o.demos ? GroupKind::Demo : o.eval ? GroupKind::Eval : GroupKind::Train;
    group.actor_id = actor_id;
    group.policy_version = version;
    group.task_id = suite.name + "/" + task->id;
    group.instruction = task->instruction;
    group.initial_state = static_cast<uint64_t>(init);
    group.incarnation = process_incarnation();
    group.settings = settings;
    const actor::BatchPolicy policy =
        source ? actor::network_policy(source->inference(), task->instruction, noise_seed, !o.eval)
               : actor::expert_policy(o.k, spec.controller, o.demo_noise, noise_seed);
    pool.rollout(*task, suite.initial_state(*task, init), policy, rollout_options, group);
    group.created_ns = dds_time();
    writer.write(group);
    if (source) source->used_once();
    if (job) queue->done(job->draw);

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
    spdlog::info("group {} {} (policy v{}): {}/{} succeeded, {} steps, {:.1f} s, {:.1f} MB ({})", g, group.task_id,
                 group.policy_version, ok, o.k, steps,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                 payload_bytes(group) / 1e6, group.group_id);
    if (o.video_every > 0 && g % o.video_every == 0) {
      const std::string path = o.video_dir + "/" + group.group_id + ".mp4";
      const auto& t = group.trajectories[0];
      video::write_video(path, t, {task->instruction, t.termination});
    }
  }
  heartbeat.set_state(ProcessState::Stopping);
  writer.flush(30s);
  spdlog::info("done: {} episodes, {} succeeded", episodes, successes);
  // Stopped by a signal before --groups: what was published stands, but a caller counting on
  // all of them (a demonstration recording) must not take this for a finished run.
  if (o.groups > 0 && g < o.groups) {
    spdlog::warn("interrupted after {} of the {} groups asked for (--groups)", g, o.groups);
    return 130;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-actor", body, argc, argv); }
