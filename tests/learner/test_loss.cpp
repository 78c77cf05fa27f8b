// The loss terms against values computed by hand, and the batch/evaluate path that
// `lfh-learner loss` prints: which instruction and which log-prob each ratio uses.
#include <catch2/catch.hpp>
#include <torch/torch.h>

#include <cmath>

#include "learner/batch.hpp"
#include "learner/loss.hpp"
#include "learner/update.hpp"
#include "tests/support/fixtures.hpp"

using namespace lfh;
using namespace lfh::learner;

TEST_CASE("group advantages use the sample standard deviation", "[loss]") {
  // mean 0.25; sample std sqrt((0.75^2 + 3 * 0.25^2) / 3) = 0.5
  const auto a = group_advantages({1, 0, 0, 0});
  REQUIRE(a.size() == 4);
  CHECK(a[0] == Catch::Detail::Approx(0.75 / (0.5 + 1e-6)).epsilon(1e-6));
  CHECK(a[1] == Catch::Detail::Approx(-0.25 / (0.5 + 1e-6)).epsilon(1e-6));
  // mean 0.5 over {1, 0.5, 0}: std 0.5
  const auto b = group_advantages({1, 0.5, 0});
  CHECK(b[0] == Catch::Detail::Approx(1.0).epsilon(1e-5));
  CHECK(b[1] == Catch::Detail::Approx(0.0).margin(1e-7));
  CHECK(b[2] == Catch::Detail::Approx(-1.0).epsilon(1e-5));
  CHECK_FALSE(has_variance({0, 0, 0, 0}));
  CHECK_FALSE(has_variance({1}));
  CHECK(has_variance({0, 0, 0.5, 0}));
}

TEST_CASE("the clipped surrogate takes the pessimistic branch, token-mean", "[loss]") {
  const auto old_lp = torch::zeros({4});
  // ratios 1.5, 0.5, 0.5, 1.5 against advantages +1, +1, -1, -1
  auto new_lp = torch::tensor({std::log(1.5f), std::log(0.5f), std::log(0.5f), std::log(1.5f)}).requires_grad_(true);
  const auto adv = torch::tensor({1.f, 1.f, -1.f, -1.f});
  const Surrogate s = clipped_surrogate(new_lp, old_lp, adv, ClipConfig{});
  // per sample: -min(1.5, 1.2) = -1.2 | -min(0.5, 0.8) = -0.5 | -min(-0.5, -0.8) = 0.8 | -min(-1.5, -1.2) = 1.5
  CHECK(s.loss.item<double>() == Catch::Detail::Approx((-1.2 - 0.5 + 0.8 + 1.5) / 4).epsilon(1e-6));
  CHECK(s.clipped[0].item<bool>());
  CHECK_FALSE(s.clipped[1].item<bool>());
  CHECK(s.clipped[2].item<bool>());
  CHECK_FALSE(s.clipped[3].item<bool>());
  s.loss.backward();
  // d/dlp of -A r = -A r on the unclipped samples, 0 on the clipped ones, / 4
  const auto g = new_lp.grad();
  CHECK(g[0].item<double>() == Catch::Detail::Approx(0).margin(1e-7));
  CHECK(g[1].item<double>() == Catch::Detail::Approx(-0.5 / 4).epsilon(1e-6));
  CHECK(g[2].item<double>() == Catch::Detail::Approx(0).margin(1e-7));
  CHECK(g[3].item<double>() == Catch::Detail::Approx(1.5 / 4).epsilon(1e-6));
}

TEST_CASE("separate low and high clip, dual clip and the log-ratio clamp", "[loss]") {
  ClipConfig c;
  c.eps_low = 0.1;
  c.eps_high = 0.3;
  const auto old_lp = torch::zeros({2});
  const auto s =
      clipped_surrogate(torch::tensor({std::log(2.f), std::log(0.5f)}), old_lp, torch::tensor({1.f, -1.f}), c);
  // -min(2, 1.3) = -1.3 ; -min(-0.5, -0.9) = 0.9
  CHECK(s.loss.item<double>() == Catch::Detail::Approx((-1.3 + 0.9) / 2).epsilon(1e-6));

  ClipConfig d;
  d.dual_clip = 3;
  const auto t = clipped_surrogate(torch::tensor({std::log(5.f)}), torch::zeros({1}), torch::tensor({-1.f}), d);
  CHECK(t.loss.item<double>() == Catch::Detail::Approx(3.0).epsilon(1e-6));  // -min(-5, -1.2) = 5, bounded by 3
  CHECK(t.dual_clipped[0].item<bool>());

  const auto u = clipped_surrogate(torch::tensor({50.f}), torch::zeros({1}), torch::tensor({1.f}), ClipConfig{});
  CHECK(u.ratio[0].item<double>() == Catch::Detail::Approx(std::exp(20.0)).epsilon(1e-4));
}

TEST_CASE("k3 KL and the capped hindsight term", "[loss]") {
  // d = ref - lp = 0.5: e^0.5 - 0.5 - 1
  CHECK(k3_kl(torch::tensor({0.f, 1.f}), torch::tensor({0.5f, 1.5f})).item<double>() ==
        Catch::Detail::Approx(std::exp(0.5) - 1.5).epsilon(1e-6));
  CHECK(k3_kl(torch::tensor({1.f}), torch::tensor({1.f})).item<double>() == Catch::Detail::Approx(0).margin(1e-9));
  auto lh = torch::tensor(1.0f).requires_grad_(true);
  const auto capped = capped_hindsight(lh, 0.5, 0.3);
  CHECK(capped.item<double>() == Catch::Detail::Approx(0.15).epsilon(1e-6));
  capped.backward();
  CHECK(lh.grad().item<double>() == 0.0);  // the cap binds: no gradient through L_H
  auto lh2 = torch::tensor(0.2f).requires_grad_(true);
  const auto c2 = capped_hindsight(lh2, 0.5, 0.3);
  CHECK(c2.item<double>() == Catch::Detail::Approx(0.1).epsilon(1e-6));
  c2.backward();
  CHECK(lh2.grad().item<double>() == Catch::Detail::Approx(0.5).epsilon(1e-6));
  CHECK(quantile({1, 2, 3, 4, 5}, 0.85) == Catch::Detail::Approx(4.4));
}

TEST_CASE("original ratios are 1 at theta_old: the learner sees what the actor's policy saw", "[loss]") {
  torch::manual_seed(3);
  policy::PolicyNet net(test::tiny_architecture());
  const auto g = test::sampled_group(net, "g0", "pick up the red cube", {1, 0, 0, 1}, 5, 7);
  const policy::Tokenizer tok(net->architecture());
  const StepBatch b = build_batch({g}, {}, tok, net->architecture());
  REQUIRE(b.orig_samples == 20);
  const LossReport rep = loss_report(net, b, UpdateOptions{}, nullptr);
  REQUIRE(rep.samples.size() == 20);
  for (const auto& s : rep.samples) CHECK(s.ratio == Catch::Detail::Approx(1.0).margin(1e-5));
}

TEST_CASE("the hindsight ratio is pi(a|o,g') over the recorded pi_old(a|o,g)", "[loss]") {
  torch::manual_seed(4);
  policy::PolicyNet net(test::tiny_architecture());
  {
    torch::NoGradGuard ng;  // make the instruction matter a lot
    for (auto& p : net->named_parameters())
      if (p.key().find("film_params") != std::string::npos) p.value().mul_(20);
  }
  const std::string g = "pick up the red cube", g2 = "push the green cube left";
  const auto group = test::sampled_group(net, "g1", g, {0, 0, 0, 0}, 4, 9);
  const auto h = test::relabeled(group, g2, {1, 0, 0.5, 0});
  const policy::Tokenizer tok(net->architecture());
  const StepBatch b = build_batch({group}, {{"g1", h}}, tok, net->architecture());
  CHECK(b.orig_samples == 0);  // all-zero rewards: no GRPO samples
  REQUIRE(b.hind_samples == 16);
  const LossReport rep = loss_report(net, b, UpdateOptions{}, nullptr);
  const auto under_g2 = test::logprobs_under(net, group, 0, g2);
  const auto under_g = test::logprobs_under(net, group, 0, g);
  int checked = 0;
  for (const auto& s : rep.samples) {
    REQUIRE(s.hindsight);
    if (b.row_group[s.row].item<int64_t>() != 0 || s.row >= 4) continue;  // trajectory 0's rows are 0..3
    CHECK(s.new_logprob == Catch::Detail::Approx(under_g2[s.row].item<double>()).margin(1e-4));
    CHECK(std::abs(s.new_logprob - under_g[s.row].item<double>()) > 1e-3);  // g would give another value
    CHECK(s.old_logprob == Catch::Detail::Approx(group.trajectories[0].steps[s.row].logprob).margin(1e-6));
    CHECK(s.ratio == Catch::Detail::Approx(std::exp(s.new_logprob - s.old_logprob)).epsilon(1e-4));
    ++checked;
  }
  CHECK(checked == 4);
  // The hindsight loss from the per-sample terms, recomputed here.
  double sum = 0;
  for (const auto& s : rep.samples) {
    const double r = s.ratio, a = s.advantage;
    sum += -std::min(r * a, std::clamp(r, 0.8, 1.2) * a);
  }
  CHECK(rep.loss_hindsight == Catch::Detail::Approx(sum / rep.samples.size()).epsilon(1e-4));
}

TEST_CASE("relabeled answers that cannot train are skipped with a reason", "[loss]") {
  torch::manual_seed(5);
  policy::PolicyNet net(test::tiny_architecture());
  const auto group = test::sampled_group(net, "g2", "pick up the red cube", {0, 0, 0, 0}, 2, 1);
  const policy::Tokenizer tok(net->architecture());
  auto flat = test::relabeled(group, "push the green cube left", {1, 1, 1, 1});
  auto b = build_batch({group}, {{"g2", flat}}, tok, net->architecture());
  CHECK(b.rows == 0);
  CHECK(b.groups[0].skipped == "no variance in the hindsight rewards");
  auto wrong = test::relabeled(group, "push the green cube left", {1, 0});
  b = build_batch({group}, {{"g2", wrong}}, tok, net->architecture());
  CHECK_THAT(b.groups[0].skipped, Catch::Contains("2 entries for 4 trajectories"));
  auto nothing = test::relabeled(group, "", {});
  nothing.status = HindsightStatus::Nothing;
  b = build_batch({group}, {{"g2", nothing}}, tok, net->architecture());
  CHECK(b.groups_kept() == 0);
  CHECK(b.groups[0].status == HindsightStatus::Nothing);
}
