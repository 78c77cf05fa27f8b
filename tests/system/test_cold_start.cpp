// The learning test of the main job: a cold start (initial success 0) on the cold_start suite,
// trained in-process with the project's own parts (EnvPool rollouts through the actor's policy
// path, the relabeler's rules with the oracle backend, the learner's batch and update), GRPO
// and LfH from the same initial network and seed.
//
// The commanded goal is out of an untrained policy's reach, so every group is all-zero: GRPO
// keeps no group and its network must come out bit-identical. LfH relabels the groups whose
// anchor shoved the cube; commanded afterwards with the goal hindsight named most, its
// mean-action success, averaged over its last networks, must have risen from the initial policy's 0.
#include <catch2/catch.hpp>
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <chrono>
#include <map>
#include <memory>

#include "actor/network_policy.hpp"
#include "actor/rollout.hpp"
#include "learner/batch.hpp"
#include "learner/sft.hpp"
#include "learner/update.hpp"
#include "policy/inference.hpp"
#include "policy/network.hpp"
#include "policy/weights.hpp"
#include "relabeler/oracle.hpp"
#include "relabeler/rules.hpp"
#include "tasks/grammar.hpp"
#include "tasks/suite.hpp"

namespace {

using namespace lfh;

// Small enough for two cores (~2.5 min): 16 px frames, K = 8, 20 control steps.
constexpr int kK = 8;
constexpr int kGroupsPerStep = 4;
constexpr int kSteps = 12;     // LfH learner steps
constexpr int kProbed = 6;     // the last steps whose networks are probed (their mean is asserted)
constexpr int kGrpoSteps = 4;  // enough to show the update leaves GRPO's network untouched
constexpr int kEpochs = 4;
constexpr double kLr = 3e-3;
constexpr uint64_t kSeed = 5;

struct Setup {
  actor::Tabletop scene = actor::load_tabletop();
  std::shared_ptr<const sim::Model> model = scene.model;
  tasks::Thresholds thresholds = scene.thresholds;
  actor::EnvSpec spec = [] {
    actor::EnvSpec s;
    s.image_size = 16;
    s.max_steps = 20;
    return s;
  }();
  actor::EnvPool pool{model, spec, thresholds, kK};
  actor::EnvPool probe_pool{model, spec, thresholds, 1};  // mean-action probes: one env suffices
  tasks::Suite suite = tasks::load_suite(tasks::suite_path("cold_start"), pool.env(0).vocabulary());
  actor::RolloutOptions rollout{.relabel_size = 16, .relabel_every = 100, .jpeg_quality = 50};
};

// The policy section of configs/close_start.yaml: 16 px, a small stem, fixed std 0.5 (enough
// exploration to shove the cube now and then).
PolicyConfig policy_config() {
  PolicyConfig c;
  c.image_size = 16;
  c.stem_channels = {8, 16};
  c.film_blocks = 1;
  c.word_dim = 16;
  c.lang_dim = 16;
  c.hidden = 64;
  c.max_words = 12;
  c.log_std = -0.7;
  c.log_std_min = -0.7;
  c.learn_log_std = false;
  // The order-blind encoder: g ("put the red cube on the plate") and g' ("push the red cube
  // forward") share three words, so what hindsight teaches under g' also moves the rollouts under
  // g, and the shoves grow into pushes within the budget. With the ordered encoder (the default)
  // the same 12 steps leave the commanded success at 0 (docs/RESULTS.md, cold start): the codes
  // of g and g' share less, and g's rollouts stay as weak as at the start.
  c.encoder = "bag";
  return c;
}

std::unique_ptr<policy::Inference> inference_of(policy::PolicyNet& net, uint64_t version) {
  return policy::Inference::from_weights(policy::make_weights(net, version, "cold-start", "test"));
}

TrajectoryGroup roll(Setup& s, actor::EnvPool& pool, policy::Inference& inf, const tasks::Task& task, int init,
                     uint64_t noise_seed, bool explore, const std::string& id) {
  TrajectoryGroup g;
  g.experiment = "cold-start";
  g.group_id = id;
  g.kind = explore ? GroupKind::Train : GroupKind::Eval;
  g.policy_version = inf.version();
  g.task_id = s.suite.name + "/" + task.id;
  g.instruction = task.instruction;
  g.initial_state = static_cast<uint64_t>(init);
  pool.rollout(task, s.suite.initial_state(task, init),
               actor::network_policy(inf, task.instruction, noise_seed, explore), s.rollout, g);
  return g;
}

// Mean-action success over the suite's initial states when commanded `instruction`.
double success_when_commanded(Setup& s, policy::PolicyNet& net, const std::string& instruction) {
  tasks::Task probe = s.suite.tasks.at(0);
  probe.instruction = instruction;
  probe.goal = tasks::parse(instruction, s.pool.env(0).vocabulary());
  auto inf = inference_of(net, 0);
  int ok = 0, n = 0;
  for (int i = 0; i < s.suite.initial_states; ++i) {
    const TrajectoryGroup g = roll(s, s.probe_pool, *inf, probe, i, 0, false, "probe-" + std::to_string(i));
    ok += g.trajectories[0].success ? 1 : 0;
    ++n;
  }
  return double(ok) / n;
}

struct RunResult {
  int groups_kept = 0, relabeled = 0;
  std::map<std::string, int> named;  // g' -> groups with a hindsight gradient
  std::vector<PolicyWeights> last;   // the networks after each of the last kProbed steps
};

RunResult train(Setup& s, policy::PolicyNet& net, bool hindsight, int steps) {
  const policy::Tokenizer tokenizer(net->architecture());
  std::vector<torch::Tensor> params;
  for (const auto& p : net->parameters())
    if (p.requires_grad()) params.push_back(p);
  torch::optim::AdamW optimizer(params, torch::optim::AdamWOptions(kLr).betas({0.9, 0.95}).eps(1e-8).weight_decay(0));
  learner::UpdateOptions uo;
  uo.epochs = kEpochs;
  uo.micro_batch = 160;
  uo.global_batch = 160;
  std::mt19937_64 rng(kSeed);
  relabeler::OracleBackend oracle(s.thresholds, OracleConfig{}, kSeed);
  relabeler::Rules rules;
  rules.seed = kSeed;
  const tasks::Task& task = s.suite.tasks.at(0);
  RunResult r;
  for (int step = 0; step < steps; ++step) {
    const auto t0 = std::chrono::steady_clock::now();
    auto inf = inference_of(net, static_cast<uint64_t>(step));
    std::vector<TrajectoryGroup> groups;
    std::map<std::string, HindsightGroup> answers;
    for (int b = 0; b < kGroupsPerStep; ++b) {
      const int init = (step * kGroupsPerStep + b) % s.suite.initial_states;
      const std::string id = "g" + std::to_string(step) + "-" + std::to_string(b);
      groups.push_back(roll(s, s.pool, *inf, task, init, kSeed * 1000003 + step * 101 + b, true, id));
      if (hindsight) answers[id] = relabeler::relabel(groups.back(), oracle, rules, "test");
    }
    const learner::StepBatch batch = learner::build_batch(groups, answers, tokenizer, net->architecture());
    const learner::UpdateStats st = learner::update(net, optimizer, batch, uo, rng, nullptr);
    int relabeled = 0;
    for (const auto& u : batch.groups) {
      relabeled += u.status == HindsightStatus::Relabeled ? 1 : 0;
      if (u.hindsight) ++r.named[answers.at(u.group_id).instruction];
    }
    if (step >= steps - kProbed) r.last.push_back(policy::make_weights(net, uint64_t(step + 1), "cold-start", "test"));
    r.groups_kept += batch.groups_kept();
    r.relabeled += relabeled;
    spdlog::info(
        "cold start {} step {}: kept {}/{}, relabeled {}, hindsight samples {}, L_H {:.4f}, clipped {:.2f}, "
        "r~ q10/50/90 {:.2f}/{:.2f}/{:.2f}, {:.1f} s",
        hindsight ? "lfh" : "grpo", step, batch.groups_kept(), kGroupsPerStep, relabeled, batch.hind_samples,
        st.loss_hindsight, st.clip_frac_hindsight, st.ratio_hindsight_q10, st.ratio_hindsight_q50,
        st.ratio_hindsight_q90, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return r;
}

std::vector<torch::Tensor> snapshot(policy::PolicyNet& net) {
  std::vector<torch::Tensor> v;
  for (const auto& p : net->parameters()) v.push_back(p.detach().clone());
  return v;
}

}  // namespace

TEST_CASE("cold start: LfH learns what hindsight names where GRPO's gradient is zero", "[slow]") {
  Setup s;
  torch::manual_seed(kSeed);
  policy::PolicyNet init(learner::architecture_for(policy_config(), s.pool.env(0).objects(), s.pool.env(0).fixtures()));
  policy::quiet_action_head(init);  // as `lfh-learner init` starts RL from scratch
  const PolicyWeights w0 = policy::make_weights(init, 0, "cold-start", "test");
  policy::PolicyNet grpo = policy::network_from_weights(w0);
  policy::PolicyNet lfh = policy::network_from_weights(w0);
  const auto before = snapshot(grpo);

  const RunResult g = train(s, grpo, false, kGrpoSteps);
  CHECK(g.groups_kept == 0);
  const auto after = snapshot(grpo);
  for (size_t i = 0; i < before.size(); ++i) REQUIRE(torch::equal(before[i], after[i]));

  const RunResult h = train(s, lfh, true, kSteps);
  REQUIRE(h.groups_kept > 0);
  REQUIRE(!h.named.empty());
  std::string most;
  for (const auto& [instruction, n] : h.named)
    if (most.empty() || n > h.named.at(most)) most = instruction;
  const double sr0 = success_when_commanded(s, init, most);
  const double sr_grpo = success_when_commanded(s, grpo, most);
  // One network's mean-action success swings from step to step (0 to 1 within a few steps at
  // this learning rate), so the claim is on the mean over the last kProbed networks.
  double sr_lfh = 0;
  std::string per_step;
  for (const auto& w : h.last) {
    policy::PolicyNet net = policy::network_from_weights(w);
    const double sr = success_when_commanded(s, net, most);
    sr_lfh += sr / double(h.last.size());
    per_step += (per_step.empty() ? "" : " ") + fmt::format("{:.2f}", sr);
  }
  spdlog::info(
      "cold start: hindsight named '{}' in {} groups; success when commanded it: initial {:.3f}, GRPO {:.3f}, LfH "
      "{:.3f} (mean of the last {} steps: {})",
      most, h.named.at(most), sr0, sr_grpo, sr_lfh, h.last.size(), per_step);
  CHECK(sr0 == 0.0);
  CHECK(sr_grpo == sr0);
  CHECK(sr_lfh >= 0.3);  // 0.61 at kSteps = 12 and 0.48 at 18, 0.35 at 24 (session 10's renderer)
}
