// The scripted experts solve their task families through the controller, from seeded layouts;
// bad actions are refused or clipped by rule.
#include <catch2/catch.hpp>

#include <random>

#include "actor/env.hpp"
#include "actor/expert.hpp"

using namespace lfh;
using namespace lfh::actor;

namespace {

std::shared_ptr<const sim::Model> scene() {
  static auto m = std::make_shared<const sim::Model>(std::string(LFH_SIM_ASSETS) + "/tabletop.xml");
  return m;
}

Env make_env(int max_steps) {
  EnvSpec spec;
  spec.max_steps = max_steps;
  return Env(scene(), spec, tasks::load_thresholds(std::string(LFH_TASKS_DIR) + "/predicates.yaml"));
}

InitialState jittered(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> j(-0.03, 0.03);
  InitialState s;
  s.objects = {{"red cube", {0.0 + j(rng), 0.0 + j(rng), 0}},    {"green cube", {0.05 + j(rng), 0.15 + j(rng), 0}},
               {"blue cube", {0.05 + j(rng), -0.12 + j(rng), 0}}, {"plate", {0.2 + j(rng), 0.2 + j(rng), 0}},
               {"bowl", {0.2 + j(rng), -0.2 + j(rng), 0}},        {"mug", {-0.12 + j(rng), 0.25 + j(rng), 0}}};
  return s;
}

int successes(const std::string& instruction, int episodes, int max_steps) {
  Env env = make_env(max_steps);
  const tasks::Goal goal = tasks::parse(instruction, env.vocabulary());
  int ok = 0;
  for (int e = 0; e < episodes; ++e) {
    Observation obs = env.reset(jittered(1000 + e), goal);
    Expert expert(goal);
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
