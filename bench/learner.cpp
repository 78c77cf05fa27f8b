// lfh-bench learner: samples per second of a full learner update (lfh::learner::update on a
// step's batch: shuffling, micro batches, the GRPO and hindsight heads, clipping, the cap,
// statistics) against, in the same run, a plain libtorch loop doing the same forward, backward
// and optimizer steps on the same model and data with nothing else around them.
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <random>

#include "bench/bench.hpp"
#include "common/log.hpp"
#include "learner/batch.hpp"
#include "learner/sft.hpp"
#include "learner/update.hpp"
#include "policy/inference.hpp"
#include "policy/weights.hpp"

namespace lfh::bench {
namespace {

struct LearnerOptions {
  int groups = 4, k = 8, steps = 40, epochs = 2, micro = 256, global = 1024, repeats = 3, threads = 2;
  double hindsight_fraction = 0.75;  // groups that also get a hindsight sample per row
};

// A step's worth of groups with random frames, actions sampled from the policy, rewards with variance.
learner::StepBatch make_batch(policy::PolicyNet& net, const LearnerOptions& o) {
  auto inf = policy::Inference::from_weights(policy::make_weights(net, 0, "bench", "bench"));
  std::mt19937_64 rng(1);
  std::normal_distribution<float> normal;
  const int side = net->architecture().image_size;
  std::vector<TrajectoryGroup> groups;
  std::map<std::string, HindsightGroup> answers;
  for (int g = 0; g < o.groups; ++g) {
    TrajectoryGroup tg;
    tg.group_id = "g" + std::to_string(g);
    tg.instruction = "pick up the red cube";
    HindsightGroup h;
    h.group_id = tg.group_id;
    h.status = HindsightStatus::Relabeled;
    h.instruction = "push the blue cube left";
    for (int i = 0; i < o.k; ++i) {
      Trajectory t;
      t.reward = i == 0 ? 1.f : 0.f;
      h.rewards.push_back(i % 2 ? 1.f : 0.f);
      for (int s = 0; s < o.steps; ++s) {
        Step st;
        st.frame.width = st.frame.height = static_cast<uint16_t>(side);
        st.frame.channels = 3;
        st.frame.data.resize(size_t(side) * side * 3);
        for (auto& b : st.frame.data) b = static_cast<uint8_t>(rng());
        const std::array<float, 4> p = {0.1f * normal(rng), 0.1f * normal(rng), 0.1f, 0.04f};
        st.proprio.assign(p.begin(), p.end());
        std::vector<float> noise(4), a, lp;
        for (auto& x : noise) x = normal(rng);
        inf->act({st.frame.data.data()}, {p}, tg.instruction, noise, a, lp);
        st.action = a;
        st.logprob = lp[0];
        t.steps.push_back(std::move(st));
      }
      tg.trajectories.push_back(std::move(t));
    }
    if (g < o.hindsight_fraction * o.groups) answers[tg.group_id] = h;
    groups.push_back(std::move(tg));
  }
  return learner::build_batch(groups, answers, policy::Tokenizer(net->architecture()), net->architecture());
}

// The baseline: the same micro batches (same sizes, same order of work) through a bare loop.
double plain_loop(policy::PolicyNet& net, torch::optim::Optimizer& opt, const learner::StepBatch& b,
                  const LearnerOptions& o) {
  const int64_t n = b.rows;
  const auto perm = torch::randperm(n, torch::kInt64);
  const int64_t samples = b.orig_samples + b.hind_samples;
  const int64_t rows_per_micro = std::max<int64_t>(1, o.micro * n / std::max<int64_t>(1, samples));
  const int64_t rows_per_global = std::max<int64_t>(1, o.global * n / std::max<int64_t>(1, samples));
  const auto t0 = Clock::now();
  for (int e = 0; e < o.epochs; ++e)
    for (int64_t gb = 0; gb < n; gb += rows_per_global) {
      opt.zero_grad();
      const int64_t ge = std::min(n, gb + rows_per_global);
      for (int64_t mb = gb; mb < ge; mb += rows_per_micro) {
        const auto rows = perm.slice(0, mb, std::min(ge, mb + rows_per_micro));
        const auto f = net->stem(b.frames.index_select(0, rows));
        const auto p = b.proprio.index_select(0, rows);
        const auto a = b.actions.index_select(0, rows);
        const auto old = b.old_logprob.index_select(0, rows);
        auto loss = -(torch::exp(net->log_prob(
                                     net->head(f, net->encode_instruction(b.orig_tokens.index_select(0, rows)), p), a) -
                                 old) *
                      b.orig_adv.index_select(0, rows))
                         .mean();
        const auto hm = b.hind_mask.index_select(0, rows).nonzero().squeeze(1);
        if (hm.numel() > 0) {
          const auto hr = rows.index_select(0, hm);
          loss = loss - (torch::exp(net->log_prob(net->head(f.index_select(0, hm),
                                                            net->encode_instruction(b.hind_tokens.index_select(0, hr)),
                                                            p.index_select(0, hm)),
                                                  a.index_select(0, hm)) -
                                    old.index_select(0, hm)) *
                         b.hind_adv.index_select(0, hr))
                            .mean();
        }
        loss.backward();
      }
      opt.step();
    }
  return seconds_since(t0);
}

int run_learner(const LearnerOptions& o) {
  log::init({"bench", "0", "warn", ""});
  torch::set_num_threads(o.threads);
  PolicyConfig pc;  // the main job's network
  torch::manual_seed(1);
  policy::PolicyNet net(
      learner::architecture_for(pc, {"red cube", "green cube", "blue cube", "bowl", "plate", "mug"}, {"drawer"}));
  const auto batch = make_batch(net, o);
  const int64_t samples = (batch.orig_samples + batch.hind_samples) * o.epochs;
  learner::UpdateOptions uo;
  uo.epochs = o.epochs;
  uo.micro_batch = o.micro;
  uo.global_batch = o.global;
  auto make_opt = [&] {
    return torch::optim::AdamW(net->parameters(),
                               torch::optim::AdamWOptions(1e-4).betas({0.9, 0.95}).weight_decay(0.01));
  };
  auto opt_a = make_opt();
  auto opt_b = make_opt();
  std::mt19937_64 rng(1);
  learner::update(net, opt_a, batch, uo, rng, nullptr);  // warm-up of both paths
  plain_loop(net, opt_b, batch, o);
  double t_update = 0, t_plain = 0;
  for (int r = 0; r < o.repeats; ++r) {  // interleaved, so a slow spell lands on both
    const auto t0 = Clock::now();
    learner::update(net, opt_a, batch, uo, rng, nullptr);
    t_update += seconds_since(t0);
    t_plain += plain_loop(net, opt_b, batch, o);
  }
  const double s_update = samples * o.repeats / t_update, s_plain = samples * o.repeats / t_plain;
  std::printf(
      "lfh-bench learner: %lld parameters, %d groups x K=%d x %d steps, %lld original + %lld hindsight samples, "
      "%d epochs, micro %d, global %d, %d torch threads\n",
      static_cast<long long>(policy::parameter_count(*net)), o.groups, o.k, o.steps,
      static_cast<long long>(batch.orig_samples), static_cast<long long>(batch.hind_samples), o.epochs, o.micro,
      o.global, o.threads);
  std::printf("  lfh update      %8.0f samples/s  (%.2f s per learner step)\n", s_update, t_update / o.repeats);
  std::printf("  plain libtorch  %8.0f samples/s  (%.2f s)\n", s_plain, t_plain / o.repeats);
  std::printf("  ratio           %8.3f  (aim >= 0.9)\n", s_update / s_plain);
  return 0;
}

}  // namespace

void add_learner(CLI::App& app) {
  auto* cmd = app.add_subcommand("learner", "learner update samples/s against a plain libtorch loop");
  auto o = std::make_shared<LearnerOptions>();
  cmd->add_option("--groups", o->groups, "groups per learner step");
  cmd->add_option("--k", o->k, "rollouts per group");
  cmd->add_option("--steps", o->steps, "control steps per rollout");
  cmd->add_option("--epochs", o->epochs);
  cmd->add_option("--micro", o->micro, "micro batch, samples");
  cmd->add_option("--global", o->global, "global batch, samples");
  cmd->add_option("--repeats", o->repeats, "timed updates of each kind");
  cmd->add_option("--threads", o->threads, "torch intra-op threads");
  cmd->callback([o] { run_learner(*o); });
}

}  // namespace lfh::bench
