// The scripted experts solve their task families through the controller, from seeded layouts;
// bad actions are refused or clipped by rule.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "actor/env.hpp"
#include "actor/expert.hpp"
#include "tasks/suite.hpp"
#include "common/config_node.hpp"
#include "tests/support/process.hpp"

#include <fstream>

using namespace lfh;
using namespace lfh::actor;

namespace {

const actor::Tabletop& tabletop() {
  static const actor::Tabletop t = actor::load_tabletop();
  return t;
}

std::shared_ptr<const sim::Model> scene() { return tabletop().model; }

Env make_env(int max_steps) {
  EnvSpec spec;
  spec.max_steps = max_steps;
  return Env(scene(), spec, tabletop().thresholds);
}

// Successes of the task's scripted expert from the suite's first n seeded initial states.
int expert_successes(Env& e, const tasks::Suite& suite, const tasks::Task& task, int n) {
  int ok = 0;
  for (int k = 0; k < n; ++k) {
    Observation obs = e.reset(suite.initial_state(task, k), task.goal, task.max_steps);
    Expert expert(task.goal, e.scene());
    StepResult r;
    while (!r.done) r = e.step(expert.act(obs, e.spec().controller).data(), &obs);
    ok += r.success;
  }
  return ok;
}

// Seeded starts from the training suite's layout.
InitialState jittered(uint64_t seed) {
  static const tasks::Suite train = [] {
    Env env = make_env(40);
    return tasks::load_suite(std::string(LFH_TASKS_DIR) + "/suites/train.yaml", env.vocabulary());
  }();
  return train.initial_state(train.tasks[0], static_cast<int>(seed));
}

int successes(const std::string& instruction, int episodes, int max_steps) {
  Env env = make_env(max_steps);
  const tasks::Goal goal = tasks::parse(instruction, env.vocabulary());
  int ok = 0;
  for (int e = 0; e < episodes; ++e) {
    Observation obs = env.reset(jittered(1000 + e), goal);
    Expert expert(goal, env.scene());
    StepResult r;
    while (!r.done) {
      const auto a = expert.act(obs, env.spec().controller);
      r = env.step(a.data(), &obs);
    }
    INFO(instruction << " episode " << e << ": " << r.termination << " after " << env.steps() << " steps, phase "
                     << expert.phase());
    CHECK(r.termination != "");
    ok += r.success;
  }
  return ok;
}

}  // namespace

TEST_CASE("the pick expert lifts each cube", "[expert]") {
  for (const char* cube : {"red cube", "green cube", "blue cube"})
    CHECK(successes(std::string("pick up the ") + cube, 10, 40) >= 9);
}

TEST_CASE("the place expert puts cubes on the plate and in the bowl", "[expert]") {
  CHECK(successes("put the red cube on the plate", 10, 80) >= 9);
  CHECK(successes("put the green cube in the bowl", 10, 80) >= 9);
}

TEST_CASE("the push expert pushes a cube each way and near a target", "[expert]") {
  CHECK(successes("push the red cube left", 10, 40) >= 9);
  CHECK(successes("push the red cube forward", 10, 40) >= 9);
  CHECK(successes("move the red cube near the blue cube", 10, 60) >= 9);
}

TEST_CASE("a NaN action is refused and an out-of-range one clipped", "[expert][env]") {
  Env env = make_env(5);
  Observation obs = env.reset(jittered(1), tasks::parse("pick up the red cube", env.vocabulary()));
  const float bad[4] = {NAN, 0, 0, 1};
  const float before[3] = {obs.proprio[0], obs.proprio[1], obs.proprio[2]};
  StepResult r = env.step(bad, &obs);
  CHECK(r.check.refused);
  CHECK(std::abs(obs.proprio[0] - before[0]) < 0.005);  // held still
  CHECK(std::abs(obs.proprio[2] - before[2]) < 0.005);
  const float big[4] = {0, 0, 5, 1};
  r = env.step(big, &obs);
  CHECK(r.check.clipped);
  CHECK_FALSE(r.check.refused);
  CHECK(obs.proprio[2] - before[2] < env.spec().controller.max_delta + 0.01);  // moved one step's worth at most
}

TEST_CASE("the experts solve every task of every suite from its seeded initial states", "[expert][suite]") {
  // A small seeded sample here; lfh-bench actor sweeps every initial state.
  constexpr int kSample = 6;
  for (const char* name : {"train", "heldout_task", "heldout_push", "heldout_push_wide", "heldout_position",
                           "close_start", "drawer", "pretrain", "heldout_compose"}) {
    Env env = make_env(40);
    const auto suite = tasks::load_suite(std::string(LFH_TASKS_DIR) + "/suites/" + name + ".yaml", env.vocabulary());
    CHECK_NOTHROW(tasks::check_layout(suite, Env::footprints()));
    for (const auto& task : suite.tasks) {
      EnvSpec spec;
      spec.max_steps = task.max_steps;
      Env e(scene(), spec, tabletop().thresholds);
      const int ok = expert_successes(e, suite, task, kSample);
      INFO(name << "/" << task.id << ": " << ok << "/" << kSample);
      // One miss in six allowed: the full sweep (lfh-bench experts, docs/PERFORMANCE.md) has
      // pretrain's left push of the green cube at 28/30, its pushes ending a few mm short.
      CHECK(ok >= kSample - 1);
    }
  }
}

TEST_CASE("suite files with bad tasks are refused at load, naming file and task", "[suite]") {
  Env env = make_env(40);
  const std::string path = test::scratch_dir() + "/suite.yaml";
  std::ofstream(path) << "suite: s\nlayout: {red cube: [0, 0, 0]}\ntasks:\n  t1: {instruction: pick up the toaster}\n";
  CHECK_THROWS_WITH(tasks::load_suite(path, env.vocabulary()), Catch::Contains("suite.yaml") &&
                                                                   Catch::Contains("task 't1'") &&
                                                                   Catch::Contains("unknown word 'toaster'"));
  std::ofstream(path) << "suite: s\nlayout: {teapot: [0, 0, 0]}\ntasks:\n  t1: {instruction: pick up the red cube}\n";
  CHECK_THROWS_WITH(tasks::load_suite(path, env.vocabulary()), Catch::Contains("'layout.teapot': not an object"));
  std::ofstream(path) << "suite: s\ntasks:\n  t1: {instruction: pick up the red cube, max_step: 3}\n";
  CHECK_THROWS_WITH(tasks::load_suite(path, env.vocabulary()), Catch::Contains("unknown key 'tasks.t1.max_step'"));
}

TEST_CASE("a suite's initial states are seeded per task and index", "[suite]") {
  Env env = make_env(40);
  const auto suite = tasks::load_suite(std::string(LFH_TASKS_DIR) + "/suites/train.yaml", env.vocabulary());
  const auto& t = suite.tasks[0];
  CHECK(suite.initial_state(t, 3).objects == suite.initial_state(t, 3).objects);
  CHECK(suite.initial_state(t, 3).objects != suite.initial_state(t, 4).objects);
  CHECK(suite.initial_state(t, 3).objects != suite.initial_state(suite.tasks[1], 3).objects);
  for (const auto& [name, p] : suite.initial_state(t, 7).objects) {
    CHECK(std::abs(p[0] - suite.layout.objects.at(name)[0]) <= suite.jitter);
    CHECK(std::abs(p[1] - suite.layout.objects.at(name)[1]) <= suite.jitter);
  }
}

TEST_CASE("a layout whose jittered objects could overlap is refused", "[suite]") {
  Env env = make_env(40);
  const std::string path = test::scratch_dir() + "/overlap.yaml";
  std::ofstream(path) << "suite: s\njitter: 0.03\nlayout: {red cube: [0, 0, 0], plate: [0.05, 0, 0]}\n"
                         "tasks:\n  t1: {instruction: pick up the red cube}\n";
  const auto suite = tasks::load_suite(path, env.vocabulary());
  CHECK_THROWS_WITH(tasks::check_layout(suite, Env::footprints()),
                    Catch::Contains("overlap.yaml") && Catch::Contains("plate") && Catch::Contains("red cube"));
}

TEST_CASE("a suite's gripper start puts the grip site there before the first observation", "[suite][env]") {
  Env env = make_env(20);
  const auto suite = tasks::load_suite(tasks::suite_path("cold_start"), env.vocabulary());
  REQUIRE(suite.layout.gripper.has_value());
  CHECK(suite.layout.gripper_closed);
  const Observation o = env.reset(suite.initial_state(suite.tasks[0], 0), suite.tasks[0].goal);
  const auto& want = *suite.layout.gripper;
  for (int k = 0; k < 3; ++k) CHECK(std::abs(o.proprio[k] - want[k]) < 0.01);
  CHECK(o.proprio[3] < 0.01);  // fingers closed
  // The red cube was not knocked over by the placement: it rests where the layout put it.
  CHECK(std::abs(o.world.objects.at("red cube")[2] - 0.02) < 0.003);
  CHECK(o.world.touching.empty());
  // Without a gripper start, the episode begins at home with open fingers.
  const Observation home = env.reset(jittered(0), suite.tasks[0].goal);
  CHECK(home.proprio[2] > 0.15);
  CHECK(home.proprio[3] > 0.05);
}

TEST_CASE("a bad gripper start is refused at load, naming the key", "[suite]") {
  Env env = make_env(20);
  const std::string path = test::scratch_dir() + "/gripper.yaml";
  std::ofstream(path) << "suite: s\ngripper: [0, 0]\ntasks:\n  t1: {instruction: pick up the red cube}\n";
  CHECK_THROWS_WITH(tasks::load_suite(path, env.vocabulary()),
                    Catch::Contains("gripper.yaml") && Catch::Contains("'gripper'"));
  std::ofstream(path) << "suite: s\ngripper: [0, 0, 0.9]\ntasks:\n  t1: {instruction: pick up the red cube}\n";
  CHECK_THROWS_WITH(tasks::load_suite(path, env.vocabulary()), Catch::Contains("z must be in"));
  std::ofstream(path) << "suite: s\ngripper: [2.0, 0, 0.1]\ntasks:\n  t1: {instruction: pick up the red cube}\n";
  const auto far = tasks::load_suite(path, env.vocabulary());
  CHECK_THROWS_WITH(env.reset(far.initial_state(far.tasks[0], 0), far.tasks[0].goal),
                    Catch::Contains("cannot start at"));
}

TEST_CASE("the blocks world: objects a task does not place wait off the table, out of view and still",
          "[scene][blocks]") {
  const Tabletop blocks = load_tabletop("blocks");
  EnvSpec spec;
  Env env(blocks, spec);
  const auto suite = tasks::load_suite(tasks::suite_path("blocks_claim"));
  const auto& task = suite.tasks.at(0);
  const InitialState init = suite.initial_state(task, 0);
  Observation obs = env.reset(init, task.goal, task.max_steps);
  const tasks::WorldState start = obs.world;
  const int camera = blocks.model->camera(spec.camera);
  int parked = 0;
  for (const auto& o : env.objects()) {
    INFO(o);
    const auto& p = start.objects.at(o);
    if (init.objects.count(o)) {
      CHECK(std::abs(p[0] - init.objects.at(o)[0]) < 0.01);
      continue;
    }
    ++parked;
    CHECK(std::abs(p[1]) > 0.8);  // on a shelf, 30 cm beside the table
    double col = 0, row = 0;
    if (sim::project(blocks.model->get(), env.sim().data(), camera, p.data(), spec.image_size, spec.image_size, &col,
                     &row))
      CHECK((col < 0 || col >= spec.image_size || row < 0 || row >= spec.image_size));
  }
  CHECK(parked == static_cast<int>(env.objects().size() - init.objects.size()));
  Expert expert(task.goal, env.scene());
  StepResult r;
  while (!r.done) r = env.step(expert.act(obs, spec.controller).data(), &obs);
  for (const auto& o : env.objects())
    if (!init.objects.count(o)) {
      INFO(o);
      const auto &a = start.objects.at(o), &b = obs.world.objects.at(o);
      CHECK(std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) < 1e-3);
    }
}

TEST_CASE("the experts solve the blocks world's held-out and retention suites", "[expert][blocks]") {
  // Three seeded states per task here; lfh-bench experts sweeps them (docs/PERFORMANCE.md). The
  // experts' nears miss one in four or so (a block tipped or left short), so one miss is allowed.
  constexpr int kSample = 3;
  const Tabletop blocks = load_tabletop("blocks");
  int all_ok = 0, all_n = 0;
  for (const char* name : {"blocks_validation", "blocks_claim", "blocks_final", "blocks_retain"}) {
    const auto suite = tasks::load_suite(tasks::suite_path(name));
    CHECK_NOTHROW(tasks::check_layout(suite, blocks.scene.footprints));
    for (const auto& task : suite.tasks) {
      EnvSpec spec;
      Env e(blocks, spec);
      const int ok = expert_successes(e, suite, task, kSample);
      INFO(name << "/" << task.id << ": " << ok << "/" << kSample);
      CHECK(ok >= kSample - 1);
      all_ok += ok;
      all_n += kSample;
    }
  }
  INFO(all_ok << "/" << all_n);
  CHECK(all_ok >= 0.9 * all_n);
}

TEST_CASE("a scene file naming what its model lacks is refused, naming the file", "[scene]") {
  const std::string path = "/tmp/lfh_test_expert_scene.yaml";
  {
    std::ofstream f(path);
    f << "scene: broken\nmodel: tabletop.xml\nobjects: {red cube: 0.029, teapot: 0.05}\n";
  }
  CHECK_THROWS_WITH(load_tabletop(path),
                    Catch::Contains(path) && Catch::Contains("object 'teapot'") && Catch::Contains("tabletop.xml"));
}
