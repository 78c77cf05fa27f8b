// SFT on a tiny demonstration set of one task: the BC loss falls and the policy, rolled out in
// the sim with its mean action, succeeds where the untrained network does not.
#include <catch2/catch.hpp>
#include <set>
#include <torch/torch.h>

#include "actor/network_policy.hpp"
#include "actor/rollout.hpp"
#include "policy/checkpoint.hpp"
#include "learner/sft.hpp"
#include "policy/inference.hpp"
#include "tests/support/fixtures.hpp"
#include "tests/support/process.hpp"

using namespace lfh;

namespace {

int successes(const std::string& ckpt, actor::EnvPool& pool, const tasks::Suite& suite, const tasks::Task& task,
              int n) {
  auto inf = policy::Inference::from_checkpoint(ckpt);
  int ok = 0;
  for (int i = 0; i < n; ++i) {
    TrajectoryGroup g;
    pool.rollout(task, suite.initial_state(task, i), actor::network_policy(*inf, task.instruction, 1, false), {}, g);
    ok += g.trajectories[0].success;
  }
  return ok;
}

std::string save(policy::PolicyNet& net, const std::string& dir) {
  policy::CheckpointMeta m;
  m.kind = "sft";
  m.architecture = net->architecture().to_json();
  return policy::save_checkpoint(dir, m, net, nullptr);
}

}  // namespace

TEST_CASE("SFT lowers the BC loss and raises success on its task", "[sft][slow]") {
  const actor::Tabletop scene = actor::load_tabletop();
  actor::EnvSpec spec;
  spec.image_size = 32;
  actor::EnvPool pool(scene.model, spec, scene.thresholds, 1);
  const auto suite = tasks::load_suite(tasks::suite_path("train"), pool.env(0).vocabulary());
  const tasks::Task& task = suite.tasks.at(4);  // push_red_fwd: BC learns it from a few demos
  REQUIRE(task.id == "push_red_fwd");
  const int n_demos = 24;
  std::vector<TrajectoryGroup> demos;
  for (int i = 0; i < n_demos; ++i) {
    TrajectoryGroup g;
    g.group_id = "demo" + std::to_string(i);
    g.instruction = task.instruction;
    // Two of three demos of a state are DART-style (noise executed, the expert's action
    // recorded): BC then also sees how to recover from the drift its own rollouts will have.
    const double noise = i < 8 ? 0.0 : 0.3;
    pool.rollout(task, suite.initial_state(task, i % 8), actor::expert_policy(1, spec.controller, noise, 7 + i), {}, g);
    if (noise == 0) REQUIRE(g.trajectories[0].success);
    demos.push_back(std::move(g));
  }
  PolicyConfig pc;
  pc.image_size = 32;
  pc.stem_channels = {16, 32};
  torch::manual_seed(3);
  policy::PolicyNet net(learner::architecture_for(pc, demos[0].scene_objects, demos[0].fixture_joints));
  const std::string dir = test::scratch_dir();
  const std::string before = save(net, dir + "/before");
  const double loss0 = learner::bc_loss(net, demos);
  SftConfig sc;
  sc.epochs = 100;
  sc.batch = 64;
  sc.val_fraction = 0;
  const auto res = learner::run_sft(net, demos, sc, 1);
  const double loss1 = learner::bc_loss(net, demos);
  INFO("BC loss " << loss0 << " -> " << loss1);
  CHECK(loss1 < 0.25 * loss0);
  CHECK(res.epochs.back().train_loss < res.epochs.front().train_loss);
  const std::string after = save(net, dir + "/after");
  const int ok0 = successes(before, pool, suite, task, 8), ok1 = successes(after, pool, suite, task, 8);
  INFO("successes on 8 training initial states: " << ok0 << " -> " << ok1);
  // 5 of 8 at this seed; over init seeds 1-5: 4, 7, 5, 6, 1. Clean demos alone gave 5 of 8,
  // then 2 on a newer machine image (its Mesa, so its frames, differ): DART demos keep a margin.
  CHECK(ok1 >= 3);
  CHECK(ok1 > ok0);
}

namespace {

// One demonstration of `steps` identical steps (blank frame, zero proprio) whose expert action
// is `push` along x; `success` as the expert's episode ended.
TrajectoryGroup synthetic_demo(const std::string& id, bool success, int steps, float push) {
  TrajectoryGroup g;
  g.group_id = id;
  g.kind = GroupKind::Demo;
  g.instruction = "push the red cube left";
  g.scene_objects = {"red cube"};
  Trajectory t;
  t.success = success;
  for (int i = 0; i < steps; ++i) {
    Step s;
    s.frame = {16, 16, 3, ImageEncoding::RawRgb8, std::vector<uint8_t>(16 * 16 * 3, 90)};
    s.proprio = {0.f, 0.f, 0.1f, 0.08f};
    s.action = {push, 0.f, 0.f, 1.f};
    t.steps.push_back(std::move(s));
  }
  g.trajectories.push_back(std::move(t));
  return g;
}

}  // namespace

TEST_CASE("SFT clones only the demonstrations whose expert succeeded", "[sft]") {
  // The failed episode pushes the other way and is longer: cloned too, it would pull the mean
  // action below zero.
  const std::vector<TrajectoryGroup> demos = {synthetic_demo("ok", true, 5, 0.6f),
                                              synthetic_demo("timed out", false, 9, -0.6f)};
  torch::manual_seed(4);
  policy::PolicyNet net(test::tiny_architecture());
  SftConfig sc;
  sc.epochs = 150;
  sc.batch = 16;
  sc.val_fraction = 0;
  const auto res = learner::run_sft(net, demos, sc, 1);
  CHECK(res.train_samples == 5);
  CHECK(res.failed_trajectories == 1);
  torch::NoGradGuard ng;
  const auto frame = torch::full({1, 16, 16, 3}, 90, torch::kUInt8);
  const auto tokens = policy::Tokenizer(net->architecture()).encode("push the red cube left");
  const auto mean =
      net->mean(frame, torch::tensor(tokens).unsqueeze(0), torch::tensor({0.f, 0.f, 0.1f, 0.08f}).unsqueeze(0));
  INFO("mean action x " << mean[0][0].item<float>());
  CHECK(mean[0][0].item<float>() > 0.4f);

  const std::vector<TrajectoryGroup> failures = {synthetic_demo("a", false, 3, 0.f),
                                                 synthetic_demo("b", false, 3, 0.f)};
  CHECK_THROWS_WITH(learner::run_sft(net, failures, sc, 1),
                    Catch::Contains("none of the 2 demonstration trajectories succeeded"));
}

TEST_CASE("SFT's shift augmentation moves each frame by at most its pad, edges repeated", "[sft]") {
  auto frame = torch::arange(16, torch::kUInt8).reshape({4, 4, 1});  // pixel (y, x) = 4y + x
  const auto s = learner::shift_frame(frame, 1, -1);
  CHECK(s[0][0][0].item<int>() == 4);   // (1, clamp(-1) = 0)
  CHECK(s[0][2][0].item<int>() == 5);   // (1, 1)
  CHECK(s[3][3][0].item<int>() == 14);  // (clamp(4) = 3, 2)

  // One bright pixel in the middle of 16 x 16 frames: after the shift it is within 2 pixels of
  // where it was, and the shifts differ between frames.
  auto frames = torch::zeros({64, 16, 16, 3}, torch::kUInt8);
  frames.select(1, 8).select(1, 8).fill_(255);
  std::mt19937_64 rng(3);
  CHECK(torch::equal(learner::random_shift(frames, 0, rng), frames));
  const auto shifted = learner::random_shift(frames, 2, rng);
  std::set<std::pair<int64_t, int64_t>> seen;
  for (int64_t i = 0; i < 64; ++i) {
    const auto hit = shifted[i].select(2, 0).nonzero();
    REQUIRE(hit.size(0) == 1);
    const int64_t y = hit[0][0].item<int64_t>(), x = hit[0][1].item<int64_t>();
    CHECK(std::abs(y - 8) <= 2);
    CHECK(std::abs(x - 8) <= 2);
    seen.insert({y, x});
  }
  CHECK(seen.size() > 10);
}
