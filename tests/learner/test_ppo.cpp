// PPO (learner.algorithm = ppo): GAE by hand, groups without a reward spread train, the critic
// learns their returns, and its head goes through a checkpoint; LfH on that critic (lfh-ppo).
#include <catch2/catch.hpp>
#include <torch/torch.h>

#include "common/config.hpp"
#include "common/error.hpp"
#include "learner/batch.hpp"
#include "learner/update.hpp"
#include "learner/value.hpp"
#include "policy/checkpoint.hpp"
#include "tests/support/fixtures.hpp"
#include "tests/support/process.hpp"

using Catch::Contains;

namespace {

lfh::learner::UpdateOptions ppo_options() {
  lfh::learner::UpdateOptions o;
  o.ppo = true;
  o.epochs = 4;
  o.micro_batch = 8;
  o.global_batch = 16;
  o.gamma = 1.0;  // a terminal reward and lambda 1: every return is R, every advantage R - V
  o.gae_lambda = 1.0;
  return o;
}

}  // namespace

TEST_CASE("GAE of a terminal reward, by hand", "[ppo]") {
  // values 0.5, 0.2; R = 1; gamma 0.9, lambda 0.5: delta_1 = 1 - 0.2 = 0.8, delta_0 = 0.9 * 0.2 -
  // 0.5 = -0.32; A_1 = 0.8, A_0 = -0.32 + 0.45 * 0.8 = 0.04; returns A + V = 0.54, 1.0.
  const lfh::learner::Gae g = lfh::learner::gae({0.5f, 0.2f}, 1.f, 0.9, 0.5);
  REQUIRE(g.advantages.size() == 2);
  CHECK(g.advantages[0] == Approx(0.04));
  CHECK(g.advantages[1] == Approx(0.8));
  CHECK(g.returns[0] == Approx(0.54));
  CHECK(g.returns[1] == Approx(1.0));
  // gamma = lambda = 1 is Monte Carlo: A_t = R - V_t.
  const lfh::learner::Gae mc = lfh::learner::gae({0.3f, 0.6f, 0.1f}, 1.f, 1.0, 1.0);
  CHECK(mc.advantages[0] == Approx(0.7));
  CHECK(mc.advantages[1] == Approx(0.4));
  CHECK(mc.advantages[2] == Approx(0.9));
  CHECK(lfh::learner::gae({}, 1.f, 0.99, 0.95).advantages.empty());
}

TEST_CASE("PPO trains on groups without a reward spread, and its critic learns their returns", "[ppo]") {
  using namespace lfh::learner;
  torch::manual_seed(23);
  lfh::policy::PolicyNet net(lfh::test::tiny_architecture());
  const lfh::policy::Tokenizer tok(net->architecture());
  const auto failed = lfh::test::sampled_group(net, "f", "pick up the red cube", {0, 0, 0, 0}, 5, 1);
  const auto solved = lfh::test::sampled_group(net, "s", "push the green cube left", {1, 1, 1, 1}, 5, 2);
  CHECK(build_batch({failed, solved}, {}, tok, net->architecture()).rows == 0);  // GRPO: no spread, nothing
  const StepBatch b = build_batch({solved, failed}, {}, tok, net->architecture(), /*every_group=*/true);
  REQUIRE(b.rows == 40);
  CHECK(b.orig_samples == 40);
  CHECK(b.groups_kept() == 2);
  CHECK(b.trajectory_begin == std::vector<int64_t>{0, 5, 10, 15, 20, 25, 30, 35, 40});
  CHECK(b.reward[0].item<float>() == 0.f);  // group_id order: "f" first
  CHECK(b.reward[39].item<float>() == 1.f);

  ValueHead value(net->architecture().hidden);
  std::vector<torch::Tensor> params = net->parameters();
  for (const auto& p : value->parameters()) params.push_back(p);
  torch::optim::AdamW opt(params, torch::optim::AdamWOptions(3e-3));
  std::mt19937_64 rng(4);
  const auto mean_weight = [&net] {
    for (const auto& p : net->named_parameters())
      if (p.key() == "mean_fc.weight") return p.value().detach().clone();
    return torch::Tensor();
  };
  const auto before = mean_weight();
  const UpdateStats first = update(net, opt, b, ppo_options(), rng, nullptr, &value);
  CHECK(first.optimizer_steps == 12);                // 40 samples in global batches of 16: 3 per epoch, 4 epochs
  CHECK_FALSE(torch::equal(before, mean_weight()));  // the policy trained, not only the critic
  // A fresh critic predicts 0 everywhere: it explains none of the returns' variance.
  CHECK(first.value_explained_variance == Approx(0.0).margin(1e-6));
  UpdateStats last = first;
  for (int i = 0; i < 15; ++i) last = update(net, opt, b, ppo_options(), rng, nullptr, &value);
  CHECK(last.value_explained_variance > 0.5);
  CHECK(last.loss_value < 0.5 * first.loss_value);

  CHECK_THROWS_WITH(update(net, opt, b, ppo_options(), rng, nullptr, nullptr), Contains("value head"));
  CHECK_THROWS_WITH(loss_report(net, b, ppo_options(), nullptr), Contains("ppo"));
}

TEST_CASE("LfH on a critic: PPO's original samples and the hindsight term in one update", "[ppo][lfh-ppo]") {
  using namespace lfh::learner;
  torch::manual_seed(25);
  lfh::policy::PolicyNet net(lfh::test::tiny_architecture());
  const lfh::policy::Tokenizer tok(net->architecture());
  const auto failed = lfh::test::sampled_group(net, "f", "pick up the red cube", {0, 0, 0, 0}, 5, 1);
  const auto mixed = lfh::test::sampled_group(net, "m", "push the green cube left", {1, 0, 0, 1}, 5, 2);
  const std::map<std::string, lfh::HindsightGroup> answers{
      {"f", lfh::test::relabeled(failed, "push the red cube left", {1, 0, 1, 0})}};
  const StepBatch b = build_batch({failed, mixed}, answers, tok, net->architecture(), /*every_group=*/true);
  CHECK(b.orig_samples == 40);  // every group's rows: the critic is the baseline
  CHECK(b.hind_samples == 20);  // the relabeled group's rows again, under g'
  // The fade counts the groups without a spread in their own rewards, not the groups PPO keeps
  // (all of them): here one of two.
  CHECK(b.uninformative_share() == 0.5);
  CHECK(build_batch({failed, mixed}, answers, tok, net->architecture()).uninformative_share() == 0.5);

  const auto trained = [&](double lambda) {
    torch::manual_seed(26);
    lfh::policy::PolicyNet copy(lfh::test::tiny_architecture());
    {
      torch::NoGradGuard ng;
      for (size_t i = 0; i < net->parameters().size(); ++i) copy->parameters()[i].copy_(net->parameters()[i]);
    }
    ValueHead value(copy->architecture().hidden);
    std::vector<torch::Tensor> params = copy->parameters();
    for (const auto& p : value->parameters()) params.push_back(p);
    torch::optim::AdamW opt(params, torch::optim::AdamWOptions(3e-3));
    std::mt19937_64 rng(4);
    UpdateOptions o = ppo_options();
    o.lambda = lambda;
    const UpdateStats st = update(copy, opt, b, o, rng, nullptr, &value);
    for (const auto& p : copy->named_parameters())
      if (p.key() == "mean_fc.weight") return std::make_pair(st, p.value().detach().clone());
    FAIL("no mean_fc.weight");
    return std::make_pair(st, torch::Tensor());
  };
  const auto [with, w_with] = trained(1.0);
  const auto [without, w_without] = trained(0.0);
  CHECK(with.loss_value > 0);                    // R = 1 rows against a critic at 0
  CHECK(with.loss_hindsight != 0);               // the hindsight term is computed ...
  CHECK(with.loss_hindsight_capped != 0);        // ... and weighs in at lambda 1 ...
  CHECK(without.loss_hindsight_capped == 0);     // ... and not at 0,
  CHECK_FALSE(torch::equal(w_with, w_without));  // so the policy steps differ.

  const auto algo = [](const std::string& a) {
    return lfh::parse_config("learner: {algorithm: " + a + "}", "a.yaml").learner;
  };
  CHECK((lfh::uses_critic(algo("lfh-ppo")) && lfh::uses_hindsight(algo("lfh-ppo"))));
  CHECK((lfh::uses_critic(algo("ppo")) && !lfh::uses_hindsight(algo("ppo"))));
  CHECK((!lfh::uses_critic(algo("lfh")) && lfh::uses_hindsight(algo("lfh"))));
  CHECK((!lfh::uses_critic(algo("grpo")) && !lfh::uses_hindsight(algo("grpo"))));
}

TEST_CASE("a PPO checkpoint keeps its value head; one without a head is refused by name", "[ppo][checkpoint]") {
  using namespace lfh::policy;
  torch::manual_seed(24);
  PolicyNet net(lfh::test::tiny_architecture());
  const int64_t hidden = net->architecture().hidden;
  lfh::learner::ValueHead value(hidden);
  {
    torch::NoGradGuard ng;
    for (auto& p : value->parameters()) p.normal_();  // the fresh head's last layer is all zeros
  }
  CheckpointMeta m;
  m.step = 3;
  m.architecture = net->architecture().to_json();
  const std::string with = save_checkpoint(lfh::test::scratch_dir() + "/ppo", m, net, nullptr, value.get());
  const std::string without = save_checkpoint(lfh::test::scratch_dir() + "/grpo", m, net, nullptr);

  lfh::learner::ValueHead back(hidden);
  PolicyNet net2(lfh::test::tiny_architecture());
  load_checkpoint(with, net2, nullptr, "", back.get());
  const auto x = torch::randn({3, hidden});
  CHECK(torch::allclose(back->forward(x), value->forward(x)));
  CHECK(back->forward(x).abs().sum().item<double>() > 0);
  CHECK_THROWS_WITH(load_checkpoint(without, net2, nullptr, "", back.get()),
                    Contains(without) && Contains("value.lfhw"));

  CHECK(lfh::parse_config("learner: {algorithm: ppo, ppo: {gamma: 0.9}}", "p.yaml").learner.ppo.gamma == 0.9);
  CHECK_THROWS_WITH(lfh::parse_config("learner: {ppo: {gamma: 1.5}}", "p.yaml"), Contains("gamma"));
  CHECK_THROWS_WITH(lfh::parse_config("learner: {ppo: {lambda: 0.9}}", "p.yaml"), Contains("lambda"));
}
