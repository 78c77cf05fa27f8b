#include "learner/sft.hpp"

#include <torch/torch.h>

#include <chrono>
#include <cstring>
#include <numeric>

#include "common/error.hpp"
#include "common/shutdown.hpp"
#include "learner/pack.hpp"
#include "tasks/grammar.hpp"

namespace lfh::learner {
namespace {

struct Samples {
  torch::Tensor frames, proprio, actions, tokens;
  int64_t n = 0;
  int64_t failed = 0;  // trajectories left out: the expert did not succeed
};

Samples to_samples(const std::vector<const TrajectoryGroup*>& groups, const policy::Architecture& arch) {
  const policy::Tokenizer tok(arch);
  // Only successful expert episodes are demonstrations: a plan that timed out or lost the cube
  // would be cloned as faithfully as one that worked.
  int64_t n = 0, failed = 0;
  for (const auto* g : groups)
    for (const auto& t : g->trajectories)
      if (t.success)
        n += static_cast<int64_t>(t.steps.size());
      else
        ++failed;
  Samples s;
  s.n = n;
  s.failed = failed;
  StepTensors rows = StepTensors::allocate(n, arch);
  s.tokens = torch::empty({n, arch.max_words}, torch::kInt64);
  int64_t* k = s.tokens.data_ptr<int64_t>();
  int64_t row = 0;
  for (const auto* g : groups) {
    const auto ids = tok.encode(g->instruction);
    for (size_t ti = 0; ti < g->trajectories.size(); ++ti) {
      if (!g->trajectories[ti].success) continue;
      for (size_t si = 0; si < g->trajectories[ti].steps.size(); ++si) {
        rows.put(row, g->trajectories[ti].steps[si], arch, "demo " + step_where(*g, ti, si));
        std::copy(ids.begin(), ids.end(), k + row * arch.max_words);
        ++row;
      }
    }
  }
  s.frames = rows.frames;
  s.proprio = rows.proprio;
  // The clone's target is the action the controller executes: the env clips to [-1, 1].
  s.actions = rows.actions.clamp(-1.0, 1.0);
  return s;
}

// The samples stay on the CPU (a demonstration set can be larger than a GPU); each batch goes to
// the network's device.
torch::Device device_of(policy::PolicyNet& net) { return net->parameters().front().device(); }

double mse(policy::PolicyNet& net, const Samples& s, int batch) {
  torch::NoGradGuard ng;
  const torch::Device d = device_of(net);
  double sum = 0;
  for (int64_t b = 0; b < s.n; b += batch) {
    const int64_t e = std::min(s.n, b + batch);
    const auto mean =
        net->mean(s.frames.slice(0, b, e).to(d), s.tokens.slice(0, b, e).to(d), s.proprio.slice(0, b, e).to(d));
    sum += (mean - s.actions.slice(0, b, e).to(d)).pow(2).sum(1).sum().item<double>();
  }
  return s.n ? sum / static_cast<double>(s.n) : 0;
}

}  // namespace

torch::Tensor shift_frame(const torch::Tensor& frame, int dy, int dx) {
  const int64_t h = frame.size(0), w = frame.size(1);
  const auto rows = (torch::arange(h, torch::kInt64) + dy).clamp(0, h - 1);
  const auto cols = (torch::arange(w, torch::kInt64) + dx).clamp(0, w - 1);
  return frame.index_select(0, rows).index_select(1, cols);
}

torch::Tensor random_shift(const torch::Tensor& frames, int pad, std::mt19937_64& rng) {
  if (pad <= 0) return frames;
  std::uniform_int_distribution<int> shift(-pad, pad);
  std::vector<torch::Tensor> out;
  out.reserve(static_cast<size_t>(frames.size(0)));
  for (int64_t i = 0; i < frames.size(0); ++i) {
    const int dy = shift(rng), dx = shift(rng);
    out.push_back(shift_frame(frames[i], dy, dx));
  }
  return torch::stack(out);
}

policy::Architecture architecture_for(const PolicyConfig& c, const std::vector<std::string>& objects,
                                      const std::vector<std::string>& fixtures) {
  policy::Architecture a;
  a.image_size = c.image_size;
  a.stem_channels.assign(c.stem_channels.begin(), c.stem_channels.end());
  a.film_blocks = c.film_blocks;
  a.word_dim = c.word_dim;
  a.lang_dim = c.lang_dim;
  a.hidden = c.hidden;
  a.max_words = c.max_words;
  a.encoder = c.encoder;
  a.log_std = c.log_std;
  a.log_std_min = c.log_std_min;
  a.learn_log_std = c.learn_log_std;
  a.vocabulary = tasks::vocabulary({objects, fixtures});
  a.validate();
  return a;
}

SftResult run_sft(policy::PolicyNet& net, const std::vector<TrajectoryGroup>& demos, const SftConfig& config,
                  uint64_t seed, const std::function<void(const SftProgress&)>& progress) {
  if (demos.empty()) throw Error("sft: no demonstration groups");
  std::vector<const TrajectoryGroup*> train, val;
  for (const auto& g : demos) {
    const uint64_t h = fnv1a64(reinterpret_cast<const uint8_t*>(g.group_id.data()), g.group_id.size());
    (double(h % 10000) / 10000.0 < config.val_fraction ? val : train).push_back(&g);
  }
  if (train.empty()) train.swap(val);
  const Samples tr = to_samples(train, net->architecture());
  const Samples va = to_samples(val, net->architecture());
  SftResult res;
  res.train_samples = tr.n;
  res.val_samples = va.n;
  res.failed_trajectories = tr.failed + va.failed;
  if (tr.n == 0)
    throw Error("sft: none of the " + std::to_string(res.failed_trajectories) +
                " demonstration trajectories succeeded: nothing to clone");

  const torch::Device d = device_of(net);
  std::vector<torch::Tensor> params;
  for (const auto& p : net->named_parameters())
    if (p.key() != "log_std") params.push_back(p.value());
  torch::optim::AdamW opt(params,
                          torch::optim::AdamWOptions(config.lr).betas({0.9, 0.95}).eps(1e-8).weight_decay(0.01));
  std::mt19937_64 rng(seed);
  std::vector<int64_t> order(tr.n);
  const auto t0 = std::chrono::steady_clock::now();
  for (int epoch = 0; epoch < config.epochs; ++epoch) {
    net->train();
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    double sum = 0;
    for (int64_t b = 0; b < tr.n; b += config.batch) {
      if (shutdown::requested()) {
        res.interrupted = true;
        return res;
      }
      const int64_t e = std::min(tr.n, b + config.batch);
      const auto idx = torch::tensor(std::vector<int64_t>(order.begin() + b, order.begin() + e));
      const auto frames = random_shift(tr.frames.index_select(0, idx), config.augment_shift, rng).to(d);
      const auto mean = net->mean(frames, tr.tokens.index_select(0, idx).to(d), tr.proprio.index_select(0, idx).to(d));
      const auto loss = (mean - tr.actions.index_select(0, idx).to(d)).pow(2).sum(1).mean();
      opt.zero_grad();
      loss.backward();
      torch::nn::utils::clip_grad_norm_(params, 1.0);
      opt.step();
      sum += loss.item<double>() * static_cast<double>(e - b);
    }
    SftProgress p;
    p.epoch = epoch + 1;
    p.epochs = config.epochs;
    p.train_loss = sum / static_cast<double>(std::max<int64_t>(1, tr.n));
    p.val_loss = va.n ? mse(net, va, 512) : p.train_loss;
    p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    res.epochs.push_back(p);
    if (progress) progress(p);
  }
  return res;
}

double bc_loss(policy::PolicyNet& net, const std::vector<TrajectoryGroup>& demos) {
  std::vector<const TrajectoryGroup*> all;
  for (const auto& g : demos) all.push_back(&g);
  return mse(net, to_samples(all, net->architecture()), 512);
}

}  // namespace lfh::learner
