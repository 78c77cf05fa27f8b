// SFT on a tiny demonstration set of one task: the BC loss falls and the policy, rolled out in
// the sim with its mean action, succeeds where the untrained network does not.
#include <catch2/catch.hpp>
#include <torch/torch.h>

#include "actor/network_policy.hpp"
#include "actor/rollout.hpp"
#include "learner/checkpoint.hpp"
#include "learner/sft.hpp"
#include "policy/inference.hpp"
#include "tests/support/process.hpp"

using namespace lfh;

namespace {

int successes(const std::string& ckpt, actor::EnvPool& pool, const tasks::Suite& suite, const tasks::Task& task, int n) {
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
  learner::CheckpointMeta m;
  m.kind = "sft";
  m.architecture = net->architecture().to_json();
  return learner::save_checkpoint(dir, m, net, nullptr);
}

}  // namespace

TEST_CASE("SFT lowers the BC loss and raises success on its task", "[sft][slow]") {
  auto model = std::make_shared<const sim::Model>(std::string(LFH_SIM_ASSETS) + "/tabletop.xml");
  actor::EnvSpec spec;
  spec.image_size = 32;
  actor::EnvPool pool(model, spec, tasks::load_thresholds(std::string(LFH_TASKS_DIR) + "/predicates.yaml"), 1);
  const auto suite = tasks::load_suite(tasks::suite_path("train"), pool.env(0).vocabulary());
  const tasks::Task& task = suite.tasks.at(4);  // push_red_fwd: BC learns it from a few demos
  REQUIRE(task.id == "push_red_fwd");
  const int n_demos = 24;
  std::vector<TrajectoryGroup> demos;
  for (int i = 0; i < n_demos; ++i) {
    TrajectoryGroup g;
    g.group_id = "demo" + std::to_string(i);
    g.instruction = task.instruction;
    pool.rollout(task, suite.initial_state(task, i % 8), actor::expert_policy(1, spec.controller), {}, g);
    REQUIRE(g.trajectories[0].success);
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
  CHECK(ok1 >= 3);  // 5 of 8 when this test was written
  CHECK(ok1 > ok0);
}
