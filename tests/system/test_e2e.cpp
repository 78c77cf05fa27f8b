// The whole system over DDS on a tiny config: learner, relabeler (oracle) and actor as separate
// processes for a few learner steps. Weights versions advance, groups and hindsight answers
// flow, metrics lines are written, a resumed learner continues from its checkpoint, and every
// process exits cleanly on its own or on SIGINT.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <fstream>
#include <set>
#include <thread>

#include "common/jsonl.hpp"
#include "common/dds.hpp"
#include "common/mcap.hpp"
#include "common/read_recording.hpp"
#include "common/topics.hpp"
#include "learner/sft.hpp"
#include "policy/checkpoint.hpp"
#include "policy/weights.hpp"
#include "tests/support/process.hpp"
#include "tests/support/samples.hpp"

using namespace lfh;
using namespace std::chrono_literals;
using Catch::Contains;

namespace {

const char* kConfig = R"(experiment: e2e
transport: {domain_id: 51}
policy: {image_size: 32, stem_channels: [8, 16], hidden: 32, lang_dim: 16, word_dim: 16}
learner:
  algorithm: lfh
  groups_per_step: 2
  steps: 3
  checkpoint_every: 2
  micro_batch: 64
  global_batch: 128
  hindsight_timeout_s: 60
  auto_cap: true                # c from the first 2 steps' hindsight losses
  auto_cap_steps: 2
actor: {suite: heldout_task, k: 4, groups_per_version: 2, max_steps: 8}
relabeler: {selection: all, mode: random-reward}   # hindsight rewards with variance from an untrained policy
)";

// kConfig with another learner.steps, written to `path`; returns the path.
std::string config_with_steps(const std::string& path, const std::string& steps) {
  std::string text = kConfig;
  text.replace(text.find("steps: 3"), 8, "steps: " + steps);
  std::ofstream(path) << text;
  return path;
}

double surrogate(double r, double a) { return -std::min(r * a, std::clamp(r, 0.8, 1.2) * a); }

std::vector<float> advantages(const std::vector<float>& r) {
  double m = 0, ss = 0;
  for (float x : r) m += x / r.size();
  for (float x : r) ss += (x - m) * (x - m);
  const double sd = std::sqrt(ss / (r.size() - 1));
  std::vector<float> a;
  for (float x : r) a.push_back(static_cast<float>((x - m) / (sd + 1e-6)));
  return a;
}

// `lfh-learner loss --json` on the recorded groups and answers, recomputed here from its
// per-sample terms and from the recording's own rewards: an independent check of the math.
void check_loss_report(const std::string& cfg, const std::string& rec, const std::string& ckpt) {
  std::string out, err;
  const int rc = test::run({test::bin("lfh-learner"), "--config", cfg, "loss", "--batch", rec, "--checkpoint", ckpt,
                            "--json", "--log-level", "warn"},
                           &out, &err, 120s);
  INFO(err);
  REQUIRE(rc == 0);
  const auto j = nlohmann::json::parse(out);
  const Recorded r = read_recording(rec);
  REQUIRE(r.groups.size() >= 6);
  std::map<std::string, std::vector<float>> adv, hadv;
  for (const auto& g : r.groups) {
    std::vector<float> rewards;
    for (const auto& t : g.trajectories) rewards.push_back(t.reward);
    adv[g.group_id] = advantages(rewards);
  }
  for (const auto& h : r.hindsight)
    if (h.status == HindsightStatus::Relabeled) hadv[h.group_id] = advantages(h.rewards);
  double sum_g = 0, sum_h = 0;
  int n_g = 0, n_h = 0;
  std::set<double> seen_adv;
  for (const auto& s : j["samples"]) {
    const double ratio =
        std::exp(std::clamp(s["new_logprob"].get<double>() - s["old_logprob"].get<double>(), -20.0, 20.0));
    CHECK(s["ratio"].get<double>() == Catch::Detail::Approx(ratio).epsilon(1e-4));
    const std::string id = s["group_id"];
    const auto& table = s["hindsight"].get<bool>() ? hadv : adv;
    REQUIRE(table.count(id));
    bool found = false;  // the sample's advantage is one of its group's
    for (float a : table.at(id)) found |= std::abs(a - s["advantage"].get<double>()) < 1e-4;
    CHECK(found);
    const double l = surrogate(ratio, s["advantage"].get<double>());
    if (s["hindsight"].get<bool>()) {
      sum_h += l;
      ++n_h;
    } else {
      sum_g += l;
      ++n_g;
    }
  }
  CHECK(n_g + n_h == static_cast<int>(j["samples"].size()));
  if (n_g) CHECK(j["loss_grpo"].get<double>() == Catch::Detail::Approx(sum_g / n_g).epsilon(1e-4).margin(1e-6));
  if (n_h) CHECK(j["loss_hindsight"].get<double>() == Catch::Detail::Approx(sum_h / n_h).epsilon(1e-4).margin(1e-6));
  CHECK(n_g + n_h > 0);
}

}  // namespace

TEST_CASE("learner, relabeler and actor train over DDS and stop cleanly", "[e2e]") {
  const std::string dir = test::scratch_dir();
  const std::string cfg = dir + "/e2e.yaml";
  std::ofstream(cfg) << kConfig;
  const Config config = load_config(cfg);
  torch::manual_seed(1);
  policy::PolicyNet net(learner::architecture_for(
      config.policy, {"red cube", "green cube", "blue cube", "bowl", "plate", "mug"}, {"drawer"}));
  policy::CheckpointMeta m;
  m.kind = "sft";
  m.architecture = net->architecture().to_json();
  const std::string init = policy::save_checkpoint(dir + "/sft", m, net, nullptr);
  const std::string metrics = dir + "/metrics.jsonl", ckpts = dir + "/checkpoints";

  const std::string rec = dir + "/batch.mcap";
  test::Process recorder(
      {test::bin("lfh-record"), "--config", cfg, "-o", rec, "--topics", "TrajectoryGroup,HindsightGroup"});
  test::Process relabeler({test::bin("lfh-relabeler"), "--config", cfg});
  test::Process actor({test::bin("lfh-actor"), "--config", cfg, "--video-every", "0"});
  // An evaluating actor beside the training one: mean action, every version, 2 episodes each.
  test::Process eval_actor({test::bin("lfh-actor"), "--config", cfg, "--id", "1", "--eval", "--eval-every", "1", "--k",
                            "1", "--groups-per-version", "2", "--video-every", "0"});
  {
    test::Process learner({test::bin("lfh-learner"), "--config", cfg, "train", "--init", init, "--metrics", metrics,
                           "--checkpoint-dir", ckpts, "--eval-every", "1", "--eval-episodes", "2"});
    const int rc = learner.wait(240s);
    INFO(learner.err());
    REQUIRE(rc == 0);
  }
  auto lines = read_jsonl(metrics);
  REQUIRE(lines.size() == 3);
  for (size_t i = 0; i < lines.size(); ++i) {
    INFO(lines[i].dump());
    CHECK(lines[i]["step"] == i + 1);
    CHECK(lines[i]["version"] == i + 1);
    CHECK(lines[i]["groups"] == 2);
    CHECK(lines[i]["rollouts"] == 8 * (i + 1));
    int answers = 0;
    for (const auto& [k, v] : lines[i]["relabel"].items()) {
      CHECK(k != "missing");
      answers += v.get<int>();
    }
    CHECK(answers == 2);  // one answer per group: selection all takes them all
    // One entry per RELABELED answer, naming both instructions and how many rollouts achieved g'
    // (random-reward mode keeps g' = g).
    const auto& named = lines[i]["hindsight"];
    REQUIRE(named.is_array());
    CHECK(static_cast<int>(named.size()) == lines[i]["relabel"].value("RELABELED", 0));
    for (const auto& n : named) {
      CHECK_FALSE(n["instruction"].get<std::string>().empty());
      CHECK(n["hindsight"].get<std::string>() == n["instruction"].get<std::string>());
      CHECK(n["achieved"].get<int>() >= 0);
      CHECK(n["achieved"].get<int>() <= 4);
    }
  }
  CHECK(policy::newest_checkpoint(ckpts).value_or("").find("step_000003") != std::string::npos);
  // The auto cap: no cap while the first two steps' losses are collected, then a finite c from
  // them, kept.
  CHECK(lines[0]["cap"].get<double>() >= 1e8);
  const double cap = lines[1]["cap"].get<double>();
  CHECK(cap < 1e8);
  CHECK(lines[2]["cap"].get<double>() == cap);
  // The EVAL groups were reported per version, not trained on (the training lines above count
  // only the training actor's groups and rollouts). The final version is always evaluated;
  // an earlier one may be skipped when the learner outpaced the evaluating actor.
  const auto evals = read_jsonl(dir + "/eval.jsonl");
  REQUIRE(!evals.empty());
  int64_t last_version = -1;
  for (const auto& e : evals) {
    INFO(e.dump());
    CHECK(e["version"].get<int64_t>() > last_version);
    last_version = e["version"].get<int64_t>();
    CHECK(e["episodes"] == 2);
    CHECK(e["rollouts"] == 8 * last_version);
    CHECK(e["success_rate"].get<double>() >= 0.0);
    int episodes = 0;
    for (const auto& [task, c] : e["tasks"].items()) episodes += c["episodes"].get<int>();
    CHECK(episodes == 2);
  }
  CHECK(last_version == 3);
  eval_actor.signal(SIGINT);
  CHECK(eval_actor.wait(30s) == 0);
  recorder.signal(SIGINT);
  REQUIRE(recorder.wait(30s) == 0);
  check_loss_report(cfg, rec, init);

  // The actor killed and started again with the same command: its groups must still be new to
  // the learner (their ids once started again from the first and were ignored as duplicates).
  actor.signal(SIGKILL);
  actor.wait(30s);
  test::Process actor2({test::bin("lfh-actor"), "--config", cfg, "--video-every", "0"});

  // Resume: continues at step 4 from the newest checkpoint, republishes its weights at once.
  std::ofstream(cfg, std::ios::app) << "";
  {
    const std::string cfg4 = config_with_steps(dir + "/e2e4.yaml", "4");
    test::Process learner({test::bin("lfh-learner"), "--config", cfg4, "train", "--resume", "--metrics", metrics,
                           "--checkpoint-dir", ckpts});
    // Strangers on the partition while it runs: a group of another experiment, a group of this
    // one the policy cannot take (another frame size), weights of another experiment. Each is
    // refused and counted; none stops a process.
    {
      Domain d(config.transport);
      Participant p(d, config.experiment);
      Writer<TrajectoryGroup> groups(p);
      Writer<PolicyWeights> weights(p);
      REQUIRE(groups.wait_for_readers(2, 60s));   // the relabeler and the learner
      REQUIRE(weights.wait_for_readers(1, 60s));  // the actor
      TrajectoryGroup stray = test::make_group(7, 4, 2, 32 * 32 * 3);
      stray.experiment = "other";
      stray.group_id = "stray-1";
      groups.write(stray);
      TrajectoryGroup odd = test::make_group(8, 4, 2, 16 * 16 * 3);  // 16 px frames for a 32 px policy
      odd.experiment = config.experiment;
      odd.group_id = "odd-1";
      odd.policy_version = 3;
      groups.write(odd);
      weights.write(policy::make_weights(net, 99, "other", "stray-learner"));
      REQUIRE(groups.flush(10s));
      REQUIRE(weights.flush(10s));
    }
    const int rc = learner.wait(180s);
    INFO(learner.err());
    REQUIRE(rc == 0);
    CHECK_THAT(learner.err(), Contains("resumed from") && Contains("step 3"));
    CHECK_THAT(learner.err(), Contains("group stray-1 belongs to experiment 'other', not 'e2e'"));
    CHECK_THAT(learner.err(), Contains("group odd-1 trajectory 0 step 0: the policy frame is not raw RGB 32x32"));
  }
  lines = read_jsonl(metrics);
  REQUIRE(lines.size() == 4);
  CHECK(lines[3]["step"] == 4);
  CHECK(lines[3]["foreign"].get<int>() >= 1);
  CHECK(lines[3]["malformed"].get<int>() >= 1);
  CHECK(lines[3]["version"] == 4);
  CHECK(lines[3]["cap"].get<double>() == cap);  // the cap state came back with the checkpoint

  // Killed without a word past its newest kept checkpoint, then resumed: the resume point (the
  // newest completed step, saved every step) loses no step; a line written after the newest
  // resume point (a kill in between) is cut back, so every step has exactly one line.
  {
    const std::string cfg0 = config_with_steps(dir + "/e2e0.yaml", "0");
    test::Process learner({test::bin("lfh-learner"), "--config", cfg0, "train", "--resume", "--metrics", metrics,
                           "--checkpoint-dir", ckpts});
    for (int i = 0; i < 900 && read_jsonl(metrics).size() < 7; ++i) std::this_thread::sleep_for(200ms);
    REQUIRE(read_jsonl(metrics).size() >= 7);  // step 7: past the kept checkpoint of step 6
    learner.signal(SIGKILL);
    learner.wait(30s);
  }
  // Kept checkpoints every 2 steps; the resume point holds an odd step between them (after an
  // even one it is gone: the kept checkpoint is the newest).
  const auto kept = policy::newest_checkpoint(ckpts);
  const auto point = policy::newest_checkpoint(ckpts + "/resume");
  REQUIRE(kept);
  policy::CheckpointMeta kept_at, killed_at;
  policy::load_policy(*kept, &kept_at);
  std::string from = *kept;
  killed_at = kept_at;
  if (point) {
    policy::load_policy(*point, &killed_at);
    CHECK(killed_at.step == kept_at.step + 1);
    from = *point;
  }
  const size_t had = read_jsonl(metrics).size();
  REQUIRE(static_cast<int64_t>(had) >= killed_at.step);
  {
    const std::string cfg9 = config_with_steps(dir + "/e2e9.yaml", std::to_string(had + 1));
    test::Process learner({test::bin("lfh-learner"), "--config", cfg9, "train", "--resume", "--metrics", metrics,
                           "--checkpoint-dir", ckpts});
    const int rc = learner.wait(180s);
    INFO(learner.err());
    REQUIRE(rc == 0);
    CHECK_THAT(learner.err(), Contains("resumed from " + from));
    if (static_cast<int64_t>(had) > killed_at.step)
      CHECK_THAT(learner.err(), Contains("metrics.jsonl: cut back to step " + std::to_string(killed_at.step)));
    else
      CHECK_THAT(learner.err(), !Contains("cut back"));
  }
  lines = read_jsonl(metrics);
  REQUIRE(lines.size() == had + 1);
  for (size_t i = 0; i < lines.size(); ++i) CHECK(lines[i]["step"] == i + 1);

  actor2.signal(SIGINT);
  relabeler.signal(SIGINT);
  CHECK(actor2.wait(30s) == 0);
  CHECK(relabeler.wait(30s) == 0);
  CHECK_THAT(actor2.err(), Contains("refused PolicyWeights version 99 from stray-learner of experiment 'other'"));
  CHECK_THAT(relabeler.err(), Contains("group stray-1 belongs to experiment 'other'"));
  CHECK_THAT(relabeler.err(), Contains("RELABELED"));
}

TEST_CASE("lfh-learner init writes an untrained checkpoint for RL from scratch, and refuses a recording without groups",
          "[e2e][init]") {
  const std::string dir = test::scratch_dir();
  const std::string out = dir + "/init";
  std::string so, err;
  // A recording of the scene (the fixture's DEMO groups) gives the vocabulary.
  int rc =
      test::run({test::bin("lfh-learner"), "init", "--scene-from",
                 std::string(LFH_SOURCE_DIR) + "/tests/data/heldout_noisy_demos.mcap", "--out", out, "--seed", "3"},
                &so, &err, 60s);
  INFO(err);
  REQUIRE(rc == 0);
  policy::CheckpointMeta meta;
  policy::PolicyNet net = policy::load_policy(out, &meta);
  CHECK(meta.kind == "init");
  const auto& words = net->architecture().vocabulary;
  CHECK(std::find(words.begin(), words.end(), "drawer") != words.end());
  const auto params = net->named_parameters();
  REQUIRE(params.contains("mean_fc.bias"));
  CHECK(params["mean_fc.bias"].abs().max().item<float>() == 0.f);  // the quiet head

  const std::string empty = dir + "/empty.mcap";
  { mcap::Writer w(empty); }
  rc = test::run({test::bin("lfh-learner"), "init", "--scene-from", empty, "--out", dir + "/init2"}, &so, &err, 60s);
  CHECK(rc == 1);
  CHECK_THAT(err, Contains("empty.mcap") && Contains("no TrajectoryGroup"));
}

TEST_CASE("lfh-learner train refuses --eval-every without --eval-episodes before it starts", "[e2e][eval]") {
  std::string out, err;
  const int rc =
      test::run({test::bin("lfh-learner"), "--domain", "52", "train", "--init", "/nonexistent", "--eval-every", "2"},
                &out, &err, 60s);
  CHECK(rc == 1);
  CHECK_THAT(err, Contains("--eval-every needs --eval-episodes"));
}
