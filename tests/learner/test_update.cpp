// The update: an all-zero group gives no gradient, its relabeled copy does and raises the
// hindsight successes' likelihood under g'; checkpoint -> resume reproduces the next update.
#include <catch2/catch.hpp>
#include <torch/torch.h>

#include <filesystem>
#include <sstream>

#include "common/config.hpp"
#include "common/error.hpp"
#include "learner/batch.hpp"
#include "policy/checkpoint.hpp"
#include "learner/exploration.hpp"
#include "learner/run_state.hpp"
#include "learner/update.hpp"
#include "tests/support/fixtures.hpp"
#include "tests/support/process.hpp"

using namespace lfh;
using namespace lfh::learner;
using namespace lfh::policy;

namespace {

std::vector<torch::Tensor> snapshot(policy::PolicyNet& net) {
  std::vector<torch::Tensor> v;
  for (const auto& p : net->parameters()) v.push_back(p.detach().clone());
  return v;
}

bool equal_params(policy::PolicyNet& net, const std::vector<torch::Tensor>& s) {
  const auto p = net->parameters();
  for (size_t i = 0; i < p.size(); ++i)
    if (!torch::equal(p[i], s[i])) return false;
  return true;
}

torch::optim::AdamW make_optimizer(policy::PolicyNet& net, double lr = 1e-3) {
  return torch::optim::AdamW(net->parameters(), torch::optim::AdamWOptions(lr).betas({0.9, 0.95}).weight_decay(0.01));
}

UpdateOptions small_update() {
  UpdateOptions o;
  o.epochs = 2;
  o.micro_batch = 8;
  o.global_batch = 16;
  return o;
}

}  // namespace

TEST_CASE("an all-zero group gives exactly zero GRPO gradient; relabeled, it raises log pi(a|o,g') of its successes",
          "[update]") {
  torch::manual_seed(11);
  policy::PolicyNet net(test::tiny_architecture());
  const std::string g = "pick up the red cube", g2 = "push the green cube left";
  const auto group = test::sampled_group(net, "z", g, {0, 0, 0, 0}, 6, 3);
  const policy::Tokenizer tok(net->architecture());
  auto opt = make_optimizer(net);
  std::mt19937_64 rng(1);

  const StepBatch plain = build_batch({group}, {}, tok, net->architecture());
  const auto before = snapshot(net);
  const UpdateStats st = update(net, opt, plain, small_update(), rng, nullptr);
  CHECK(plain.rows == 0);
  CHECK(st.optimizer_steps == 0);
  CHECK(equal_params(net, before));

  const auto lp_success_before = test::logprobs_under(net, group, 0, g2).mean().item<double>();
  const auto lp_fail_before = test::logprobs_under(net, group, 1, g2).mean().item<double>();
  const StepBatch hind =
      build_batch({group}, {{"z", test::relabeled(group, g2, {1, 0, 0, 0})}}, tok, net->architecture());
  REQUIRE(hind.hind_samples == 24);
  const UpdateStats st2 = update(net, opt, hind, small_update(), rng, nullptr);
  CHECK(st2.optimizer_steps == 4);  // 24 samples per epoch in global batches of 16: 2 per epoch
  CHECK(st2.grad_norm > 0);
  CHECK(st2.grad_norm_grpo == 0);
  CHECK(st2.grad_norm_hindsight > 0);
  CHECK_FALSE(equal_params(net, before));
  const double d_success = test::logprobs_under(net, group, 0, g2).mean().item<double>() - lp_success_before;
  const double d_fail = test::logprobs_under(net, group, 1, g2).mean().item<double>() - lp_fail_before;
  CHECK(d_success > 0);
  // The failures' log-probs need not fall in absolute terms (the ratio clip stops the push on
  // negative-advantage samples whose r~ is already below 1 - eps, and the shared network moves
  // them along with the success), but the success must gain on them: a flipped advantage would
  // reverse this.
  CHECK(d_success > d_fail);
}

TEST_CASE("steps a person drove enter neither term: their actions move nothing", "[update][human]") {
  torch::manual_seed(17);
  policy::PolicyNet net(test::tiny_architecture());
  const policy::Tokenizer tok(net->architecture());
  const std::string g = "pick up the red cube", g2 = "push the green cube left";
  auto group = test::sampled_group(net, "h", g, {1, 0, 0, 1}, 4, 5);
  for (auto& t : group.trajectories) t.steps[1].human = t.steps[2].human = true;  // an intervention, two steps
  const std::map<std::string, HindsightGroup> answer = {{"h", test::relabeled(group, g2, {0, 1, 1, 0})}};
  const StepBatch b = build_batch({group}, answer, tok, net->architecture());
  CHECK(b.rows == 16);
  CHECK(b.human_steps == 8);
  CHECK(b.orig_samples == 8);
  CHECK(b.hind_samples == 8);
  // Whatever the person's actions were, the update is the same.
  auto other = group;
  for (auto& t : other.trajectories)
    for (int s : {1, 2}) t.steps[s].action = {0.9f, -0.9f, 0.9f, -0.9f};
  const auto run = [&](const TrajectoryGroup& grp) {
    policy::PolicyNet n(test::tiny_architecture());
    torch::NoGradGuard no_grad;
    for (size_t i = 0; i < n->parameters().size(); ++i) n->parameters()[i].copy_(net->parameters()[i]);
    torch::GradMode::set_enabled(true);
    auto opt = make_optimizer(n);
    std::mt19937_64 rng(3);
    std::map<std::string, HindsightGroup> a = {{"h", test::relabeled(grp, g2, {0, 1, 1, 0})}};
    update(n, opt, build_batch({grp}, a, tok, n->architecture()), small_update(), rng, nullptr);
    return snapshot(n);
  };
  const auto after_a = run(group), after_b = run(other);
  for (size_t i = 0; i < after_a.size(); ++i) CHECK(torch::equal(after_a[i], after_b[i]));
  // Without the marks the same change of actions moves the result.
  auto unmarked = other;
  for (auto& t : unmarked.trajectories)
    for (auto& st : t.steps) st.human = false;
  auto plain = group;
  for (auto& t : plain.trajectories)
    for (auto& st : t.steps) st.human = false;
  const auto after_c = run(plain), after_d = run(unmarked);
  bool differs = false;
  for (size_t i = 0; i < after_c.size(); ++i) differs |= !torch::equal(after_c[i], after_d[i]);
  CHECK(differs);
}

TEST_CASE("hindsight_fade's share: the groups of a step whose original rewards have no spread", "[update][fade]") {
  torch::manual_seed(5);
  policy::PolicyNet net(test::tiny_architecture());
  const policy::Tokenizer tok(net->architecture());
  const auto failed = test::sampled_group(net, "a", "pick up the red cube", {0, 0, 0, 0}, 4, 1);
  const auto mixed = test::sampled_group(net, "b", "pick up the red cube", {1, 0, 0, 1}, 4, 2);
  const auto solved = test::sampled_group(net, "c", "pick up the red cube", {1, 1, 1, 1}, 4, 3);
  CHECK(build_batch({failed, solved}, {}, tok, net->architecture()).uninformative_share() == 1.0);
  CHECK(build_batch({failed, mixed}, {}, tok, net->architecture()).uninformative_share() == 0.5);
  CHECK(build_batch({mixed}, {}, tok, net->architecture()).uninformative_share() == 0.0);
  CHECK(build_batch({}, {}, tok, net->architecture()).uninformative_share() == 1.0);
  CHECK(parse_config("learner: {hindsight_fade: true}", "f.yaml").learner.hindsight_fade);
  CHECK_THROWS_WITH(parse_config("learner: {hindsight_fade: 2}", "f.yaml"), Catch::Contains("hindsight_fade"));
}

TEST_CASE("lambda scales and the cap stops the hindsight gradient", "[update]") {
  torch::manual_seed(12);
  policy::PolicyNet net(test::tiny_architecture());
  const auto group = test::sampled_group(net, "c", "pick up the red cube", {0, 0, 0, 0}, 4, 5);
  const policy::Tokenizer tok(net->architecture());
  const StepBatch hind = build_batch({group}, {{"c", test::relabeled(group, "push the green cube left", {1, 0, 0, 0})}},
                                     tok, net->architecture());
  auto opt = make_optimizer(net);
  std::mt19937_64 rng(1);
  UpdateOptions o = small_update();
  o.epochs = 1;
  o.lambda = 0.5;
  o.cap = -1e9;  // every micro batch's L_H is above it
  const auto before = snapshot(net);
  const UpdateStats st = update(net, opt, hind, o, rng, nullptr);
  CHECK(st.cap_bind_frac == 1.0);
  CHECK(st.grad_norm == 0);
  CHECK(st.loss_hindsight_capped == Catch::Detail::Approx(0.5 * -1e9));
  (void)before;
}

TEST_CASE("checkpoint then resume gives the same next update as an uninterrupted run", "[update][checkpoint]") {
  const auto dir = test::scratch_dir() + "/checkpoints";
  torch::manual_seed(21);
  policy::PolicyNet net(test::tiny_architecture());
  const auto g1 = test::sampled_group(net, "a", "pick up the red cube", {1, 0, 0, 1}, 5, 1);
  const auto g2 = test::sampled_group(net, "b", "pick up the blue cube", {0, 1, 0, 0}, 5, 2);
  const policy::Tokenizer tok(net->architecture());
  const auto b1 = build_batch({g1}, {}, tok, net->architecture());
  const auto b2 =
      build_batch({g2}, {{"b", test::relabeled(g2, "push the red cube left", {1, 1, 0, 0})}}, tok, net->architecture());
  auto opt = make_optimizer(net);
  std::mt19937_64 rng(99);
  update(net, opt, b1, small_update(), rng, nullptr);

  CheckpointMeta m;
  m.version = 1;
  m.step = 1;
  m.architecture = net->architecture().to_json();
  m.config_hash = "cfg";
  std::ostringstream rs;
  rs << rng;
  m.rng_state = rs.str();
  const std::string path = save_checkpoint(dir, m, net, &opt);
  CHECK(newest_checkpoint(dir) == path);

  update(net, opt, b2, small_update(), rng, nullptr);  // the uninterrupted run's step 2
  const auto expected = snapshot(net);

  torch::manual_seed(777);  // a fresh process would initialise differently
  policy::PolicyNet resumed(test::tiny_architecture());
  auto opt2 = make_optimizer(resumed);
  const CheckpointMeta back = load_checkpoint(path, resumed, &opt2, "cfg");
  CHECK(back.version == 1);
  std::mt19937_64 rng2;
  std::istringstream(back.rng_state) >> rng2;
  update(resumed, opt2, b2, small_update(), rng2, nullptr);
  CHECK(equal_params(resumed, expected));

  // Another config or another architecture is refused by name.
  policy::PolicyNet other(test::tiny_architecture());
  CHECK_THROWS_WITH(load_checkpoint(path, other, nullptr, "other"), Catch::Contains("learner config cfg"));
  auto arch = test::tiny_architecture();
  arch.hidden = 32;
  policy::PolicyNet bigger(arch);
  CHECK_THROWS_WITH(load_checkpoint(path, bigger, nullptr), Catch::Contains("architecture"));
}

TEST_CASE("a run's exploration noise replaces the initial one and nothing else", "[update][exploration]") {
  torch::manual_seed(3);
  policy::PolicyNet net(test::tiny_architecture());
  const double before = exploration_std(net);
  policy::PolicyNet wide = with_exploration_std(net, 0.5);
  CHECK(exploration_std(wide) == Approx(0.5).epsilon(1e-6));
  CHECK(exploration_std(net) == Approx(before));  // the original is untouched
  // What a checkpoint keeps (a float log-std) is the same noise; one percent more is not.
  CHECK(same_exploration_std(0.5, exploration_std(wide)));
  CHECK_FALSE(same_exploration_std(0.5, 0.505));
  CHECK(wide->architecture().log_std == Approx(std::log(0.5)));
  CHECK(wide->architecture().hash() != net->architecture().hash());  // checkpoints and weights say which noise

  // Same mean action, wider samples: every other parameter was copied.
  auto a = net->named_parameters(), b = wide->named_parameters();
  REQUIRE(a.size() == b.size());
  for (const auto& p : a) {
    if (p.key() == "log_std") continue;
    INFO(p.key());
    CHECK(torch::equal(p.value(), b[p.key()]));
  }
  // The recorded log-prob is that of the new distribution: at the mean, log N(m; m, s) is
  // -log s - log sqrt(2 pi) per component, so the two differ by A (log s_before - log 0.5).
  const int A = net->architecture().action_dim;
  const auto m = torch::zeros({1, A});
  const double gap = (wide->log_prob(m, m) - net->log_prob(m, m)).item<double>();
  CHECK(gap == Approx(A * (std::log(before) - std::log(0.5))).epsilon(1e-5));

  CHECK_THROWS_WITH(with_exploration_std(net, 0.0), Catch::Contains("positive"));
  CHECK_THROWS_WITH(with_exploration_std(net, std::nan("")), Catch::Contains("positive"));
  CHECK_THROWS_WITH(with_exploration_std(net, 1e-3), Catch::Contains("below the architecture's floor"));
}

TEST_CASE("the decoupled hindsight ratio starts at 1 and carries the capped off-policy weight in the advantage",
          "[update][decoupled]") {
  torch::manual_seed(13);
  policy::PolicyNet net(test::tiny_architecture());
  const std::string g = "pick up the red cube", g2 = "push the green cube left";
  const auto group = test::sampled_group(net, "d", g, {0, 0, 0, 0}, 4, 5);
  const policy::Tokenizer tok(net->architecture());
  const StepBatch b = build_batch({group}, {{"d", test::relabeled(group, g2, {1, 0, 0, 0})}}, tok, net->architecture());
  REQUIRE(b.hind_samples == 16);  // 4 trajectories x 4 steps
  UpdateOptions paper = small_update();
  UpdateOptions dec = paper;
  dec.decoupled = true;
  dec.weight_cap = 1.0;
  const LossReport rp = loss_report(net, b, paper, nullptr);
  const LossReport rd = loss_report(net, b, dec, nullptr);
  REQUIRE(rp.samples.size() == rd.samples.size());
  int weights_below_cap = 0, far_from_one = 0;
  for (size_t k = 0; k < rd.samples.size(); ++k) {
    const SampleTerm& p = rp.samples[k];
    const SampleTerm& d = rd.samples[k];
    REQUIRE(p.row == d.row);
    REQUIRE(p.hindsight);
    // At theta_old the paper's ratio is pi(a|o,g')/pi_old(a|o,g), not 1; the decoupled one is 1.
    CHECK(d.ratio == Catch::Detail::Approx(1.0).margin(1e-5));
    CHECK(d.old_logprob == Catch::Detail::Approx(d.new_logprob).margin(1e-5));
    far_from_one += std::abs(p.ratio - 1.0) > 1e-3;
    // The advantage is scaled by min(w, cap), w = pi_old(a|o,g')/pi_old(a|o,g) = the paper's ratio here.
    const double w = std::min(p.ratio, 1.0);
    CHECK(d.advantage == Catch::Detail::Approx(p.advantage * w).margin(1e-5));
    weights_below_cap += p.ratio < 1.0;
  }
  CHECK(far_from_one > 0);       // the test means something only if g' moves the policy
  CHECK(weights_below_cap > 0);  // and if some weights are not the cap

  // The update logs the weights' quantiles and how often the cap bound.
  auto opt = make_optimizer(net);
  std::mt19937_64 rng(1);
  const UpdateStats st = update(net, opt, b, dec, rng, nullptr);
  CHECK(st.weight_hindsight_q10 <= st.weight_hindsight_q50);
  CHECK(st.weight_hindsight_q50 <= st.weight_hindsight_q90);
  CHECK(st.weight_cap_frac == Catch::Detail::Approx(1.0 - weights_below_cap / 16.0));
  CHECK(st.grad_norm_hindsight > 0);
}

TEST_CASE("kl_hindsight adds the hindsight samples, judged under g', to the KL term", "[update][kl]") {
  torch::manual_seed(14);
  policy::PolicyNet net(test::tiny_architecture());
  policy::PolicyNet ref(test::tiny_architecture());  // another init: a KL above zero
  const auto group = test::sampled_group(net, "k", "pick up the red cube", {1, 0, 0, 0}, 4, 5);
  const policy::Tokenizer tok(net->architecture());
  const StepBatch b = build_batch({group}, {{"k", test::relabeled(group, "push the green cube left", {0, 1, 0, 0})}},
                                  tok, net->architecture());
  REQUIRE(b.orig_samples == 16);
  REQUIRE(b.hind_samples == 16);  // 4 trajectories x 4 steps
  UpdateOptions o = small_update();
  o.kl_beta = 0.1;
  const double kl_orig = loss_report(net, b, o, &ref).kl;
  o.kl_hindsight = true;
  const double kl_both = loss_report(net, b, o, &ref).kl;
  CHECK(kl_orig > 0);
  CHECK(kl_both > 0);
  CHECK(kl_both != Catch::Detail::Approx(kl_orig));  // a mean over 32 samples, half of them under g'
}

TEST_CASE("the auto lambda: the median gradient-norm ratio of the first steps, kept through a checkpoint",
          "[update][auto_lambda]") {
  LearnerConfig c;
  c.auto_lambda = true;
  c.hindsight_lambda = 0.5;
  c.auto_cap_steps = 3;
  RunState s = RunState::fresh(c);
  CHECK(s.lambda == 0.5);
  CHECK_FALSE(s.lambda_fixed);
  const double grpo[] = {1.0, 3.0, 2.0}, hind[] = {0.5, 0.25, 0.5};  // of lambda * L_H, lambda = 0.5
  for (int k = 0; k < 3; ++k) {
    UpdateStats us;
    us.grad_norm_grpo = grpo[k];
    us.grad_norm_hindsight = hind[k];
    s.advance(us, c);
    if (k < 2) CHECK(s.lambda == 0.5);  // the configured one until the last early step
  }
  // ratios 1/1, 3/0.5, 2/1 -> median 2
  CHECK(s.lambda_fixed);
  CHECK(s.lambda == Approx(2.0));
  const RunState back = RunState::restored(s.meta(test::tiny_architecture(), "h"), c);
  CHECK(back.lambda == Approx(2.0));
  CHECK(back.lambda_fixed);
  // A step whose hindsight gradient is zero (no hindsight samples, or the cap bound) is no measurement.
  RunState t = RunState::fresh(c);
  UpdateStats none;
  none.grad_norm_grpo = 1;
  for (int k = 0; k < 3; ++k) t.advance(none, c);
  CHECK_FALSE(t.lambda_fixed);
  CHECK(t.lambda == 0.5);
}

TEST_CASE("hindsight_pull aims the auto lambda at a fraction of the original term's pull", "[update][auto_lambda]") {
  LearnerConfig c;
  c.auto_lambda = true;
  c.hindsight_lambda = 1.0;
  c.auto_cap_steps = 2;
  c.hindsight_pull = 0.25;
  RunState s = RunState::fresh(c);
  for (int k = 0; k < 2; ++k) {
    UpdateStats us;
    us.grad_norm_grpo = 4.0;
    us.grad_norm_hindsight = 1.0;  // of lambda 1 * L_H: the ratio is 4
    s.advance(us, c);
  }
  CHECK(s.lambda_fixed);
  CHECK(s.lambda == Approx(1.0));  // 0.25 x 4: hindsight pulls a quarter as hard as the original term
  // Without the auto lambda the pull has nothing to aim; a config that sets it alone is refused.
  CHECK(parse_config("learner: {auto_lambda: true, hindsight_pull: 0.5}", "f.yaml").learner.hindsight_pull == 0.5);
  CHECK_THROWS_WITH(parse_config("learner: {hindsight_pull: 0.5}", "f.yaml"),
                    Catch::Contains("hindsight_pull") && Catch::Contains("auto_lambda"));
  CHECK_THROWS_WITH(parse_config("learner: {auto_lambda: true, hindsight_pull: 0}", "f.yaml"),
                    Catch::Contains("hindsight_pull"));
}

TEST_CASE("the gradient cosine: 1 when the relabel repeats the original group, -1 when it inverts it", "[update]") {
  torch::manual_seed(13);
  policy::PolicyNet net(test::tiny_architecture());
  const std::string g = "pick up the red cube";
  const auto group = test::sampled_group(net, "z", g, {1, 0, 0, 0}, 6, 3);
  const policy::Tokenizer tok(net->architecture());
  const auto cosine = [&](const std::vector<float>& hindsight_rewards) {
    policy::PolicyNet copy(test::tiny_architecture());  // the same weights each time
    {
      torch::NoGradGuard ng;
      for (size_t i = 0; i < net->parameters().size(); ++i) copy->parameters()[i].copy_(net->parameters()[i]);
    }
    auto opt = make_optimizer(copy);
    std::mt19937_64 rng(1);
    const StepBatch b =
        build_batch({group}, {{"z", test::relabeled(group, g, hindsight_rewards)}}, tok, copy->architecture());
    return update(copy, opt, b, small_update(), rng, nullptr).grad_cosine;
  };
  // The same instruction and rewards: the hindsight term is the original term again.
  CHECK(cosine({1, 0, 0, 0}) == Approx(1.0).margin(1e-4));
  // The rewards inverted: every advantage's sign flips, and so does the gradient.
  CHECK(cosine({0, 1, 1, 1}) == Approx(-1.0).margin(1e-4));
  // Without a hindsight term there is no cosine.
  auto opt = make_optimizer(net);
  std::mt19937_64 rng(1);
  const StepBatch plain = build_batch({group}, {}, tok, net->architecture());
  CHECK(std::isnan(update(net, opt, plain, small_update(), rng, nullptr).grad_cosine));
}

TEST_CASE("the paper's lambda rule: the median |L_GRPO| / |min(L_H, c)| of the first steps", "[update][auto_lambda]") {
  LearnerConfig c;
  c.auto_lambda = true;
  c.lambda_rule = "loss";
  c.hindsight_lambda = 1.0;
  c.hindsight_cap = 0.5;
  c.auto_cap_steps = 3;
  RunState s = RunState::fresh(c);
  const double grpo[] = {-0.2, 0.3, 0.1}, hind[] = {0.1, 2.0, -0.05};  // L_H 2.0 is capped at 0.5
  for (int k = 0; k < 3; ++k) {
    UpdateStats us;
    us.micro_batches = 2;
    us.loss_grpo = grpo[k];
    us.loss_hindsight = hind[k];
    us.grad_norm_grpo = 100;  // what the gradient rule would read: ignored here
    us.grad_norm_hindsight = 1;
    s.advance(us, c);
  }
  // ratios 0.2/0.1 = 2, 0.3/0.5 = 0.6, 0.1/0.05 = 2 -> median 2
  CHECK(s.lambda_fixed);
  CHECK(s.lambda == Approx(2.0));
  // A step without hindsight samples measures nothing.
  RunState t = RunState::fresh(c);
  UpdateStats none;
  none.micro_batches = 1;
  none.loss_grpo = 0.3;
  for (int k = 0; k < 3; ++k) t.advance(none, c);
  CHECK_FALSE(t.lambda_fixed);
  CHECK_THROWS_WITH(parse_config("learner: {lambda_rule: loss}", "f.yaml"),
                    Catch::Contains("lambda_rule") && Catch::Contains("auto_lambda"));
  CHECK_THROWS_WITH(parse_config("learner: {auto_lambda: true, lambda_rule: losses}", "f.yaml"),
                    Catch::Contains("lambda_rule"));
}
