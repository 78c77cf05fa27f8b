// Small synthetic policies and groups for the learner's tests: random frames, a tiny network,
// and groups whose behaviour log-probs come from the actor's own inference path.
#pragma once

#include <torch/torch.h>

#include <random>
#include <string>
#include <vector>

#include "common/messages.hpp"
#include "policy/inference.hpp"
#include "policy/network.hpp"
#include "policy/weights.hpp"

namespace lfh::test {

inline lfh::policy::Architecture tiny_architecture() {
  lfh::policy::Architecture a;
  a.image_size = 16;
  a.stem_channels = {8, 8};
  a.film_blocks = 1;
  a.word_dim = 8;
  a.lang_dim = 8;
  a.hidden = 16;
  a.max_words = 10;
  a.vocabulary = {"blue", "cube", "green", "left", "on", "pick", "plate", "push", "put", "red", "the", "up"};
  return a;
}

// A group of K trajectories of `steps` steps under `instruction`, actions sampled from `net`
// through policy::Inference (the actor's path), so the recorded log-probs are pi_old's.
inline lfh::TrajectoryGroup sampled_group(lfh::policy::PolicyNet& net, const std::string& id,
                                          const std::string& instruction, const std::vector<float>& rewards, int steps,
                                          uint64_t seed) {
  using namespace lfh;
  auto inf = policy::Inference::from_weights(policy::make_weights(net, 0, "test", "test"));
  const int side = net->architecture().image_size, A = net->architecture().action_dim;
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal;
  std::uniform_int_distribution<int> byte(0, 255);
  TrajectoryGroup g;
  g.experiment = "test";
  g.group_id = id;
  g.instruction = instruction;
  for (size_t i = 0; i < rewards.size(); ++i) {
    Trajectory t;
    t.reward = rewards[i];
    t.success = rewards[i] > 0.5f;
    for (int s = 0; s < steps; ++s) {
      Step st;
      st.frame.width = st.frame.height = static_cast<uint16_t>(side);
      st.frame.channels = 3;
      st.frame.data.resize(size_t(side) * side * 3);
      for (auto& b : st.frame.data) b = static_cast<uint8_t>(byte(rng));
      std::array<float, 4> p = {normal(rng) * 0.1f, normal(rng) * 0.1f, 0.1f + 0.05f * normal(rng), 0.04f};
      st.proprio.assign(p.begin(), p.end());
      std::vector<float> noise(A), a, lp;
      for (auto& x : noise) x = normal(rng);
      inf->act({st.frame.data.data()}, {p}, instruction, noise, a, lp);
      st.action = a;
      st.logprob = lp[0];
      t.steps.push_back(std::move(st));
    }
    g.trajectories.push_back(std::move(t));
  }
  return g;
}

inline lfh::HindsightGroup relabeled(const lfh::TrajectoryGroup& g, const std::string& instruction,
                                     const std::vector<float>& rewards) {
  lfh::HindsightGroup h;
  h.experiment = g.experiment;
  h.group_id = g.group_id;
  h.status = lfh::HindsightStatus::Relabeled;
  h.original_instruction = g.instruction;
  h.instruction = instruction;
  h.rewards = rewards;
  return h;
}

// log pi(a | o, instruction) of every step of trajectory i, straight from the network.
inline torch::Tensor logprobs_under(lfh::policy::PolicyNet& net, const lfh::TrajectoryGroup& g, size_t i,
                                    const std::string& instruction) {
  torch::NoGradGuard ng;
  const auto& steps = g.trajectories[i].steps;
  const int side = net->architecture().image_size;
  auto f = torch::empty({int64_t(steps.size()), side, side, 3}, torch::kUInt8);
  auto p = torch::empty({int64_t(steps.size()), 4});
  auto a = torch::empty({int64_t(steps.size()), net->architecture().action_dim});
  for (size_t s = 0; s < steps.size(); ++s) {
    std::memcpy(f[s].data_ptr<uint8_t>(), steps[s].frame.data.data(), steps[s].frame.data.size());
    p[s] = torch::tensor(steps[s].proprio);
    a[s] = torch::tensor(steps[s].action);
  }
  const lfh::policy::Tokenizer tok(net->architecture());
  const auto tokens = tok.encode_batch(std::vector<std::string>(steps.size(), instruction));
  return net->log_prob(net->mean(f, tokens, p), a);
}

}  // namespace lfh::test
