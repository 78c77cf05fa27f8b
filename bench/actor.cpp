// lfh-bench actor: env steps per second on one core through the actor's rollout path (env pool,
// controller IK, observation, privileged state, relabeler JPEGs, the policy: by default an
// untrained network of the default architecture, sampled, one batched forward per lock-step
// step), against the bare cost of the same simulation in the same run: from each physics state
// the rollout passed through, mj_step x substeps + one render, and one batched forward of the
// same network per K env steps. Starting the baseline from the rollout's own states (arm moving,
// fingers on cubes) gives it the same contacts to solve; a resting arm would be cheaper.
//
// lfh-bench experts: the full sweep of the scripted experts over every task and initial state
// of the suites (ctest runs a small seeded sample of it).
#include <mujoco/mujoco.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "actor/expert.hpp"
#include "common/video.hpp"
#include "actor/network_policy.hpp"
#include "actor/rollout.hpp"
#include "learner/sft.hpp"
#include "policy/weights.hpp"
#include "bench/bench.hpp"
#include "common/error.hpp"
#include "common/log.hpp"
#include "common/process.hpp"

namespace lfh::bench {
namespace {

struct ActorOptions {
  int groups = 6;
  int k = 8;
  int image_size = 64;
  int relabel_every = 5;
  std::string policy = "network";  // network | expert
};

// The dynamic state of one env at one control step: what mj_step needs to continue from it.
struct Snapshot {
  std::vector<mjtNum> qpos, qvel, act, ctrl, warmstart;
  mjtNum time = 0;
};

Snapshot take(const mjModel* m, const mjData* d) {
  Snapshot s;
  s.qpos.assign(d->qpos, d->qpos + m->nq);
  s.qvel.assign(d->qvel, d->qvel + m->nv);
  s.act.assign(d->act, d->act + m->na);
  s.ctrl.assign(d->ctrl, d->ctrl + m->nu);
  s.warmstart.assign(d->qacc_warmstart, d->qacc_warmstart + m->nv);
  s.time = d->time;
  return s;
}

void restore(const Snapshot& s, mjData* d) {
  std::copy(s.qpos.begin(), s.qpos.end(), d->qpos);
  std::copy(s.qvel.begin(), s.qvel.end(), d->qvel);
  std::copy(s.act.begin(), s.act.end(), d->act);
  std::copy(s.ctrl.begin(), s.ctrl.end(), d->ctrl);
  std::copy(s.warmstart.begin(), s.warmstart.end(), d->qacc_warmstart);
  d->time = s.time;
}

int run_actor(const ActorOptions& o) {
  log::init({"bench", "0", "warn", ""});
  tune_allocator_for_large_samples();  // as lfh-actor does
  torch::set_num_threads(1);           // one core, as the figure says
  const actor::Tabletop scene = actor::load_tabletop();
  const auto& model = scene.model;
  const auto& thresholds = scene.thresholds;
  actor::EnvSpec spec;
  spec.image_size = o.image_size;
  actor::EnvPool pool(model, spec, thresholds, o.k);
  const auto suite = tasks::load_suite(std::string(LFH_TASKS_DIR) + "/suites/train.yaml", pool.env(0).vocabulary());
  const bool network = o.policy == "network";
  PolicyConfig pc;
  pc.image_size = o.image_size;
  torch::manual_seed(1);
  policy::PolicyNet net(learner::architecture_for(pc, pool.env(0).objects(), pool.env(0).fixtures()));
  auto inference = policy::Inference::from_weights(policy::make_weights(net, 0, "bench", "bench"));
  // Each env's state at each policy call, kept for the baseline; the copying is timed and taken
  // out of the actor's figure.
  std::vector<Snapshot> snapshots;
  double snapshot_s = 0;
  auto policy_for = [&](const tasks::Task& task, uint64_t seed) -> actor::BatchPolicy {
    auto inner = network ? actor::network_policy(*inference, task.instruction, seed, true)
                         : actor::expert_policy(o.k, spec.controller);
    return [&, inner](const actor::PolicyInput& in, std::vector<std::array<float, sim::kActionDim>>& actions,
                      std::vector<float>& logprobs) {
      const auto t = Clock::now();
      for (int id : in.env_ids) snapshots.push_back(take(model->get(), pool.env(id).sim().data()));
      snapshot_s += seconds_since(t);
      inner(in, actions, logprobs);
    };
  };

  // Baseline: from every state the rollout passed through, bare physics + one policy-frame render.
  sim::Sim bare(model);
  bare.reset_to_key("home");
  sim::Renderer renderer(*model, o.image_size, o.image_size);
  std::vector<uint8_t> rgb(3 * o.image_size * o.image_size);
  const int substeps = pool.env(0).controller().substeps();
  const int cam = model->camera("agentview");
  // The policy's share of the baseline: one batched forward of K frames per K env steps.
  const std::vector<const uint8_t*> frames(o.k, rgb.data());
  const std::vector<std::array<float, 4>> proprio(o.k, std::array<float, 4>{0.f, 0.f, 0.2f, 0.08f});
  const std::vector<float> noise(static_cast<size_t>(o.k) * sim::kActionDim, 0.5f);
  std::vector<float> actions, logprobs;
  auto bare_steps = [&](const std::vector<Snapshot>& from) {
    for (size_t s = 0; s < from.size(); ++s) {
      restore(from[s], bare.data());
      for (int k = 0; k < substeps; ++k) mj_step(model->get(), bare.data());
      renderer.render(bare.data(), cam, rgb.data());
      if (network && s % o.k == 0) inference->act(frames, proprio, "pick up the red cube", noise, actions, logprobs);
    }
  };

  // One warm-up group and bare block (renderers compile their shaders on first use), then
  // groups and bare blocks of the same step count interleaved, so that a slow spell of this
  // shared machine lands on both.
  {
    TrajectoryGroup warm;
    pool.rollout(suite.tasks[0], suite.initial_state(suite.tasks[0], 99), policy_for(suite.tasks[0], 99), {}, warm);
    bare_steps(snapshots);
  }
  long steps = 0;
  double actor_s = 0, bare_s = 0;
  for (int g = 0; g < o.groups; ++g) {
    const auto& task = suite.tasks[g % suite.tasks.size()];
    TrajectoryGroup group;
    snapshots.clear();
    snapshot_s = 0;
    const auto t0 = Clock::now();
    actor::RolloutOptions ro;
    ro.relabel_every = o.relabel_every;
    pool.rollout(task, suite.initial_state(task, g), policy_for(task, static_cast<uint64_t>(g)), ro, group);
    actor_s += seconds_since(t0) - snapshot_s;
    long n = 0;
    for (const auto& t : group.trajectories) n += static_cast<long>(t.steps.size());
    if (static_cast<long>(snapshots.size()) != n)
      throw Error("bench actor: " + std::to_string(snapshots.size()) + " states kept for " + std::to_string(n) +
                  " steps");
    steps += n;
    const auto t1 = Clock::now();
    bare_steps(snapshots);
    bare_s += seconds_since(t1);
  }

  std::printf(
      "lfh-bench actor: %d groups x K=%d, %ld env steps (%d physics steps each), %dx%d frames, 1 core, "
      "policy: %s\n",
      o.groups, o.k, steps, substeps, o.image_size, o.image_size,
      network ? "untrained network (sampled)" : "scripted experts");
  std::printf("%-52s %10s %12s\n", "", "steps/s", "ms/step");
  std::printf("%-52s %10.1f %12.3f\n", "actor rollout path", steps / actor_s, 1e3 * actor_s / steps);
  std::printf(
      "%-52s %10.1f %12.3f\n",
      network ? "bare (rollout's states): physics + render + forward/K" : "bare (rollout's states): physics + render",
      steps / bare_s, 1e3 * bare_s / steps);
  std::printf("overhead over bare = %.1f %% (aim <= 15 %%)\n", 100.0 * (actor_s / bare_s - 1.0));
  return 0;
}

struct ExpertsOptions {
  int states = 0;
  std::vector<std::string> suites = {
      "train",       "heldout_task", "heldout_push", "heldout_push_wide", "heldout_position",
      "close_start", "drawer",       "pretrain",     "heldout_compose"};
  std::vector<std::string> tasks;  // ids; empty: every task
  bool why = false;
  std::string video_dir;  // a captioned mp4 of each failed episode
};

// One line on a failed episode: how it ended, by how much the goal missed, where the goal's
// object went and what else the expert moved on the way.
void explain_failure(int k, const actor::StepResult& r, const tasks::Task& task, const tasks::WorldState& w0,
                     const tasks::WorldState& w1, const tasks::Thresholds& th) {
  const double margin = tasks::judge(task.goal, w0, w1, th).margin;
  const auto& a = w0.objects.at(task.goal.object);
  const auto& b = w1.objects.at(task.goal.object);
  std::string moved;
  for (const auto& [name, p0] : w0.objects) {
    if (name == task.goal.object) continue;
    const auto& p1 = w1.objects.at(name);
    const double d = std::hypot(p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]);
    if (d > 0.01) moved += fmt::format(" {} {:.3f} m", name, d);
  }
  std::printf("    state %d: %s, margin %.3f; %s [%.3f %.3f %.3f] -> [%.3f %.3f %.3f]; moved:%s\n", k,
              r.termination.c_str(), margin, task.goal.object.c_str(), a[0], a[1], a[2], b[0], b[1], b[2],
              moved.empty() ? " nothing else" : moved.c_str());
}

int run_experts(const ExpertsOptions& o) {
  log::init({"bench", "0", "warn", ""});
  int all_ok = 0, all_n = 0;
  std::printf("%-18s %-18s %10s\n", "suite", "task", "success");
  for (const auto& suite_name : o.suites) {
    const char* name = suite_name.c_str();
    actor::EnvSpec spec;
    const std::string file = tasks::suite_path(name);
    const actor::Tabletop t = actor::load_tabletop(tasks::suite_scene(file));
    actor::Env env(t, spec);
    const auto suite = tasks::load_suite(file, t.scene.vocabulary());
    for (const auto& task : suite.tasks) {
      if (!o.tasks.empty() && std::find(o.tasks.begin(), o.tasks.end(), task.id) == o.tasks.end()) continue;
      const int n = o.states > 0 ? std::min(o.states, suite.initial_states) : suite.initial_states;
      int ok = 0;
      std::vector<std::string> why;
      for (int k = 0; k < n; ++k) {
        actor::Observation obs = env.reset(suite.initial_state(task, k), task.goal, task.max_steps);
        const tasks::WorldState w0 = obs.world;
        actor::Expert expert(task.goal, env.scene());
        actor::StepResult r;
        while (!r.done) r = env.step(expert.act(obs, spec.controller).data(), &obs);
        ok += r.success;
        if (!r.success && o.why) {
          std::fflush(stdout);
          explain_failure(k, r, task, w0, obs.world, t.thresholds);
        }
        if (!r.success && !o.video_dir.empty()) {  // the same episode again, recorded at 128 px
          actor::EnvSpec vs = spec;
          vs.image_size = 128;
          actor::EnvPool one(t, vs, 1);
          TrajectoryGroup g;
          actor::RolloutOptions ro;
          ro.relabel_every = 0;
          one.rollout(task, suite.initial_state(task, k), actor::expert_policy(1, vs.controller), ro, g);
          std::filesystem::create_directories(o.video_dir);
          video::write_video(fmt::format("{}/{}_{}_{}.mp4", o.video_dir, suite.name, task.id, k), g.trajectories[0],
                             {task.instruction, g.trajectories[0].termination}, 10, 384);
        }
      }
      std::printf("%-18s %-18s %5d/%-4d %5.1f %%\n", name, task.id.c_str(), ok, n, 100.0 * ok / n);
      std::fflush(stdout);
      all_ok += ok;
      all_n += n;
    }
  }
  std::printf("all: %d/%d = %.1f %% (aim >= 90 %% per task)\n", all_ok, all_n, 100.0 * all_ok / std::max(1, all_n));
  return 0;
}

}  // namespace

void add_actor(CLI::App& app) {
  auto o = std::make_shared<ActorOptions>();
  auto* c = app.add_subcommand("actor", "actor env steps/s against bare mj_step + render");
  c->add_option("--groups", o->groups);
  c->add_option("--k", o->k);
  c->add_option("--image-size", o->image_size);
  c->add_option("--relabel-every", o->relabel_every, "steps between relabeler frames (as lfh-actor)");
  c->add_option("--policy", o->policy, "network (untrained, sampled) or expert")
      ->check(CLI::IsMember({"network", "expert"}));
  c->callback([o] { run_actor(*o); });
  auto eo = std::make_shared<ExpertsOptions>();
  auto* e = app.add_subcommand("experts", "scripted experts over every task and initial state of the suites");
  e->add_option("--states", eo->states, "initial states per task (0: all the suite has)");
  e->add_option("--suites", eo->suites, "the suites to sweep (default: every tabletop suite with experts)")
      ->delimiter(',');
  e->add_option("--tasks", eo->tasks, "only these task ids")->delimiter(',');
  e->add_flag("--why", eo->why, "a line per failed episode: how it ended, the margin, what moved");
  e->add_option("--video-dir", eo->video_dir, "a captioned mp4 of every failed episode");
  e->callback([eo] { run_experts(*eo); });
}

}  // namespace lfh::bench
