// lfh-actor as a separate process: the groups it publishes, field by field, and the same
// groups again from the same seed.
#include <catch2/catch.hpp>

#include <torch/torch.h>

#include <cmath>
#include <fstream>

#include "common/dds.hpp"
#include "common/topics.hpp"
#include "learner/batch.hpp"
#include "policy/checkpoint.hpp"
#include "learner/sft.hpp"
#include "learner/update.hpp"
#include "policy/weights.hpp"
#include "tasks/predicates.hpp"
#include "tasks/privileged.hpp"
#include "tests/support/process.hpp"

using namespace lfh;
using namespace std::chrono_literals;
using Catch::Contains;

namespace {

const std::vector<std::string> kSceneObjects = {"red cube", "green cube", "blue cube", "bowl", "plate", "mug"};

std::vector<TrajectoryGroup> run_actor(uint32_t domain, const std::string& exp, const std::vector<std::string>& extra,
                                       size_t expect) {
  Domain d(test::on_domain(domain));
  Participant p(d, exp);
  Reader<TrajectoryGroup> r(p);
  std::vector<std::string> argv = {test::bin("lfh-actor"), "--domain", std::to_string(domain), "--experiment", exp};
  argv.insert(argv.end(), extra.begin(), extra.end());
  test::Process actor(argv);
  std::vector<TrajectoryGroup> got;
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  while (got.size() < expect && std::chrono::steady_clock::now() < deadline && (actor.running() || !got.empty()))
    for (auto& g : r.take(100ms)) got.push_back(std::move(g));
  for (auto& g : r.take(200ms)) got.push_back(std::move(g));
  const int rc = actor.wait(30s);
  INFO(actor.err());
  REQUIRE(rc == 0);
  return got;
}

}  // namespace

TEST_CASE("lfh-actor --demos publishes complete DEMO groups", "[actor]") {
  const auto groups = run_actor(31, "act", {"--demos", "--groups", "2", "--k", "3", "--seed", "5"}, 2);
  REQUIRE(groups.size() == 2);
  for (const auto& g : groups) {
    INFO(g.group_id << " " << g.instruction);
    CHECK(g.schema_version == kSchemaVersion);
    CHECK(g.experiment == "act");
    CHECK(g.kind == GroupKind::Demo);
    CHECK(g.actor_id == "actor0");
    CHECK(g.task_id.rfind("train/", 0) == 0);
    CHECK_FALSE(g.instruction.empty());
    CHECK(g.scene_objects == kSceneObjects);
    CHECK(g.fixture_joints == std::vector<std::string>{"drawer"});
    REQUIRE(g.trajectories.size() == 3);
    for (const auto& t : g.trajectories) {
      REQUIRE_FALSE(t.steps.empty());
      CHECK(t.success);  // the experts solve training tasks
      CHECK(t.reward == 1.f);
      CHECK(t.termination == "success");
      for (const auto& s : t.steps) {
        CHECK(s.frame.encoding == ImageEncoding::RawRgb8);
        CHECK(s.frame.width == 64);
        CHECK(s.frame.data.size() == 64u * 64u * 3u);
        CHECK(s.proprio.size() == 4);
        CHECK(s.action.size() == 4);
        CHECK(s.state.object_pose.size() == 6u * 7u);
        CHECK(s.state.touching.size() == 6);
        CHECK(s.state.fixture_qpos.size() == 1);
      }
      // Relabeler frames: JPEG, every 5 steps from step 0, and the final one.
      REQUIRE(t.relabel_frames.size() == t.relabel_frame_steps.size());
      REQUIRE(t.relabel_frames.size() >= 2);
      CHECK(t.relabel_frame_steps.front() == 0);
      CHECK(t.relabel_frame_steps.back() == t.steps.size());
      for (const auto& f : t.relabel_frames) {
        CHECK(f.encoding == ImageEncoding::Jpeg);
        CHECK(f.width == 128);
        REQUIRE(f.data.size() > 2);
        CHECK((f.data[0] == 0xFF && f.data[1] == 0xD8));
      }
    }
    // K rollouts of one group share the initial state: the same first observation.
    CHECK(g.trajectories[0].steps[0].state == g.trajectories[1].steps[0].state);
    CHECK(g.trajectories[0].steps[0].frame == g.trajectories[2].steps[0].frame);
  }
  CHECK(groups[0].group_id != groups[1].group_id);
}

TEST_CASE("the same seed gives the same groups", "[actor]") {
  auto a = run_actor(32, "seed.a", {"--demos", "--groups", "2", "--k", "2", "--seed", "9"}, 2);
  auto b = run_actor(32, "seed.b", {"--demos", "--groups", "2", "--k", "2", "--seed", "9"}, 2);
  REQUIRE(a.size() == 2);
  REQUIRE(b.size() == 2);
  for (size_t i = 0; i < 2; ++i) {
    a[i].created_ns = b[i].created_ns = 0;
    a[i].experiment = b[i].experiment = "";
    a[i].incarnation = b[i].incarnation = "";  // two processes: two instances
    CHECK(a[i] == b[i]);
  }
}

TEST_CASE("lfh-actor refuses a bad suite with the file and the task", "[actor]") {
  const std::string path = test::scratch_dir() + "/bad_suite.yaml";
  std::ofstream(path)
      << "suite: bad\nlayout: {red cube: [0, 0, 0]}\ntasks:\n  t: {instruction: pick up the red toaster}\n";
  std::string out, err;
  const int rc = test::run(
      {test::bin("lfh-actor"), "--domain", "33", "--demos", "--groups", "1", "--suite", path, "--wait-readers", "0"},
      &out, &err, 60s);
  CHECK(rc == 1);
  CHECK_THAT(err, Contains("bad_suite.yaml") && Contains("task 't'") && Contains("unknown word 'toaster'"));
}

TEST_CASE("lfh-actor refuses --eval-every without --eval", "[actor]") {
  std::string out, err;
  const int rc = test::run({test::bin("lfh-actor"), "--domain", "33", "--eval-every", "2", "--wait-readers", "0"}, &out,
                           &err, 60s);
  CHECK(rc == 1);
  CHECK_THAT(err, Contains("--eval-every") && Contains("needs --eval"));
}

namespace {

// A fresh policy for the tabletop scene saved as a checkpoint (version `version`).
std::string policy_checkpoint(const std::string& name, uint64_t version, lfh::policy::PolicyNet* out = nullptr) {
  torch::manual_seed(5);
  lfh::policy::PolicyNet net(learner::architecture_for(PolicyConfig{}, kSceneObjects, {"drawer"}));
  policy::CheckpointMeta m;
  m.kind = "sft";
  m.version = version;
  m.architecture = net->architecture().to_json();
  const std::string dir = policy::save_checkpoint(test::scratch_dir() + "/" + name, m, net, nullptr);
  if (out) *out = net;
  return dir;
}

}  // namespace

TEST_CASE("lfh-actor runs a checkpoint: TRAIN groups whose log-probs the learner reproduces", "[actor][policy]") {
  lfh::policy::PolicyNet net(nullptr);
  const std::string ckpt = policy_checkpoint("ckpt", 7, &net);
  const std::vector<std::string> args = {"--checkpoint", ckpt, "--groups", "2", "--k", "3", "--seed", "4"};
  const auto groups = run_actor(34, "pol", args, 2);
  REQUIRE(groups.size() == 2);
  for (const auto& g : groups) {
    CHECK(g.kind == GroupKind::Train);
    CHECK(g.policy_version == 7);
    REQUIRE(g.trajectories.size() == 3);
    // Exploration: the K rollouts of one initial state take different actions.
    CHECK(g.trajectories[0].steps[0].action != g.trajectories[1].steps[0].action);
    for (const auto& t : g.trajectories)
      for (const auto& s : t.steps) CHECK(std::isfinite(s.logprob));
  }
  // At theta = theta_old every original ratio is 1: the learner sees what the actor's policy saw.
  auto copy = groups;
  for (auto& g : copy)
    for (size_t i = 0; i < g.trajectories.size(); ++i) g.trajectories[i].reward = i == 0 ? 1.f : 0.f;
  const lfh::policy::Tokenizer tok(net->architecture());
  const auto batch = learner::build_batch(copy, {}, tok, net->architecture());
  REQUIRE(batch.orig_samples > 0);
  const auto rep = learner::loss_report(net, batch, learner::UpdateOptions{}, nullptr);
  double worst = 0;
  for (const auto& s : rep.samples) worst = std::max(worst, std::abs(s.ratio - 1.0));
  CHECK(worst < 1e-5);

  // Same seed, same weights: the same rollouts.
  auto again = run_actor(34, "pol.b", args, 2);
  REQUIRE(again.size() == 2);
  for (size_t i = 0; i < 2; ++i) {
    again[i].created_ns = groups[i].created_ns;
    again[i].experiment = groups[i].experiment;
    again[i].incarnation = groups[i].incarnation;
    CHECK(again[i] == groups[i]);
  }
}

TEST_CASE("lfh-actor waits for weights, refuses a corrupt sample, and rolls one group per version", "[actor][policy]") {
  lfh::policy::PolicyNet net(nullptr);
  policy_checkpoint("unused", 0, &net);
  const uint32_t domain = 35;
  Domain d(test::on_domain(domain));
  Participant p(d, "wait");
  Reader<TrajectoryGroup> groups(p);
  Writer<PolicyWeights> weights(p);
  test::Process actor({test::bin("lfh-actor"), "--domain", std::to_string(domain), "--experiment", "wait", "--groups",
                       "2", "--k", "2", "--groups-per-version", "1", "--seed", "3"});
  REQUIRE(weights.wait_for_readers(1, 30s));
  auto bad = lfh::policy::make_weights(net, 1, "wait", "test");
  bad.checksum ^= 1;
  weights.write(bad);
  CHECK(groups.take(4s).empty());  // nothing rolled with refused weights
  weights.write(lfh::policy::make_weights(net, 2, "wait", "test"));
  std::vector<TrajectoryGroup> got;
  for (auto t = std::chrono::steady_clock::now(); got.empty() && std::chrono::steady_clock::now() - t < 60s;)
    for (auto& g : groups.take(200ms)) got.push_back(std::move(g));
  REQUIRE(got.size() == 1);
  CHECK(got[0].policy_version == 2);
  CHECK(groups.take(3s).empty());  // lag 0: waits for the next version
  weights.write(lfh::policy::make_weights(net, 3, "wait", "test"));
  for (auto t = std::chrono::steady_clock::now(); got.size() < 2 && std::chrono::steady_clock::now() - t < 60s;)
    for (auto& g : groups.take(200ms)) got.push_back(std::move(g));
  REQUIRE(got.size() == 2);
  CHECK(got[1].policy_version == 3);
  CHECK(actor.wait(30s) == 0);
  CHECK_THAT(actor.err(), Contains("refused PolicyWeights") && Contains("checksum mismatch"));
}

TEST_CASE("actor.max_steps caps policy rollouts, not demonstrations", "[actor][policy]") {
  // A placement demo takes ~55 control steps; cut at the cap, SFT would clone half a plan.
  const std::string config = test::scratch_dir() + "/capped.yaml";
  std::ofstream(config) << "actor:\n  max_steps: 6\n";
  const auto demos =
      run_actor(35, "cap.demos", {"--config", config, "--demos", "--groups", "2", "--k", "1", "--seed", "5"}, 2);
  REQUIRE(demos.size() == 2);
  for (const auto& g : demos) {
    INFO(g.task_id);
    CHECK(g.trajectories[0].success);
    CHECK(g.trajectories[0].steps.size() > 6);
  }
  const std::string ckpt = policy_checkpoint("cap", 1);
  const auto rollouts =
      run_actor(35, "cap.policy", {"--config", config, "--checkpoint", ckpt, "--groups", "1", "--k", "2"}, 1);
  REQUIRE(rollouts.size() == 1);
  for (const auto& t : rollouts[0].trajectories) CHECK(t.steps.size() <= 6);
}

TEST_CASE("actor.reward progress: a failed rollout earns its goal's progress, as the recorded states give it",
          "[actor][policy][progress]") {
  // The cold start shoves the red cube now and then: some rollouts move it toward the plate.
  const std::string config = test::scratch_dir() + "/progress.yaml";
  std::ofstream(config) << "actor:\n  reward: progress\n";
  const std::string ckpt = policy_checkpoint("progress", 1);
  const auto groups =
      run_actor(36, "progress",
                {"--config", config, "--checkpoint", ckpt, "--suite", "cold_start", "--groups", "3", "--k", "4"}, 3);
  REQUIRE(groups.size() == 3);
  const tasks::Thresholds th = tasks::load_thresholds(std::string(LFH_TASKS_DIR) + "/predicates.yaml");
  int partial = 0;
  for (const auto& g : groups) {
    const tasks::Goal goal = tasks::parse(g.instruction, {g.scene_objects, g.fixture_joints});
    for (const auto& t : g.trajectories) {
      INFO(g.group_id << " " << t.termination);
      const auto w0 = tasks::world_from(t.steps.front().state, g.scene_objects, g.fixture_joints, "step 0");
      const auto w1 = tasks::world_from(t.final_state, g.scene_objects, g.fixture_joints, "final");
      CHECK(t.reward == Approx(tasks::progress(goal, w0, w1, th)).margin(1e-4));  // float32 states
      CHECK(t.success == (t.reward == 1.f));
      partial += t.reward > 0 && t.reward < 1;
    }
  }
  CHECK(partial > 0);  // otherwise the test would not tell progress from the sparse reward
}

TEST_CASE("actor shards split one draw sequence: together they roll what one actor would, none twice",
          "[actor][shard]") {
  const auto draws = [](const std::vector<TrajectoryGroup>& gs) {
    std::vector<std::string> v;
    for (const auto& g : gs) v.push_back(g.task_id + "#" + std::to_string(g.initial_state));
    return v;
  };
  const std::vector<std::string> common = {"--demos", "--k", "1", "--seed", "9"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), common.begin(), common.end());
    return extra;
  };
  const auto one = draws(run_actor(37, "shard.all", with({"--groups", "4"}), 4));
  const auto s0 = draws(run_actor(
      37, "shard.0", with({"--groups", "2", "--set", "actor.shard_index=0", "--set", "actor.shard_count=2"}), 2));
  const auto s1 = draws(run_actor(
      37, "shard.1", with({"--groups", "2", "--set", "actor.shard_index=1", "--set", "actor.shard_count=2"}), 2));
  REQUIRE(one.size() == 4);
  REQUIRE(s0.size() == 2);
  REQUIRE(s1.size() == 2);
  CHECK(s0 == std::vector<std::string>{one[0], one[2]});
  CHECK(s1 == std::vector<std::string>{one[1], one[3]});
}
