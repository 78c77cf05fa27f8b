// The language-conditioned visuomotor policy: a language-free convolutional stem (its output
// can be cached per observation), an instruction encoder over the task grammar's words, FiLM
// blocks through which the instruction modulates the visual features, and a Gaussian action head
// with a state-independent, floored log-std.
//
// The instruction encoder is a GRU over the words in order ("gru"): "put the bowl on the plate"
// and "put the plate on the bowl" are different goals and must get different codes, and one
// shared recurrent map from words to a code is what lets a word learnt in one composition carry
// over to another. "bag" is the earlier mean of word + position embeddings, order-blind (the sum
// of the position embeddings depends on the length alone), kept so that its checkpoints load.
//
// The policy is always evaluated at an (observation, instruction) pair given from outside: the
// hindsight ratio needs pi(a | o, g') for actions that were sampled under g. Actor and learner
// run this same code.
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/container/modulelist.h>
#include <torch/nn/modules/conv.h>
#include <torch/nn/modules/embedding.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/rnn.h>

#include <cstdint>
#include <string>
#include <vector>

#include "policy/architecture.hpp"

namespace lfh::policy {

// Words to token ids: 0 pads, 1 is a word outside the vocabulary (a hindsight label may use
// one), 2 + index in the sorted vocabulary otherwise.
class Tokenizer {
 public:
  explicit Tokenizer(const Architecture& arch);
  // Normalised like the grammar (case, punctuation). Throws lfh::Error when the instruction has
  // more than max_words words or none.
  std::vector<int64_t> encode(const std::string& instruction) const;
  // One [n, max_words] int64 tensor.
  torch::Tensor encode_batch(const std::vector<std::string>& instructions) const;
  int unknown_words(const std::string& instruction) const;

 private:
  std::vector<std::string> words_;
  int max_words_;
};

class PolicyNetImpl : public torch::nn::Module {
 public:
  explicit PolicyNetImpl(const Architecture& arch);

  // uint8 [B, H, W, 3] (top row first) -> stem features [B, C, h, w]. Language-free.
  torch::Tensor stem(const torch::Tensor& frames);
  // int64 [B, max_words] -> [B, lang_dim].
  torch::Tensor encode_instruction(const torch::Tensor& tokens);
  // Stem features, instruction encoding and proprio [B, proprio_dim] -> action mean [B, A].
  torch::Tensor head(const torch::Tensor& features, const torch::Tensor& lang, const torch::Tensor& proprio);
  // head() in its two parts: the trunk [B, hidden] (what PPO's value head reads too) and the
  // action mean computed from it.
  torch::Tensor trunk(const torch::Tensor& features, const torch::Tensor& lang, const torch::Tensor& proprio);
  torch::Tensor action_mean(const torch::Tensor& trunk);
  torch::Tensor mean(const torch::Tensor& frames, const torch::Tensor& tokens, const torch::Tensor& proprio);
  // The floored log-std [A].
  torch::Tensor log_std() const;
  // Exact log-density of `actions` [B, A] under N(mean, exp(log_std)^2), summed over components.
  torch::Tensor log_prob(const torch::Tensor& mean, const torch::Tensor& actions) const;

  const Architecture& architecture() const { return arch_; }

 private:
  int64_t lang_to_head() const { return arch_.encoder == "gru" ? arch_.lang_dim : 0; }
  Architecture arch_;
  torch::nn::ModuleList stem_convs_;
  torch::nn::ModuleList film_convs_;
  torch::nn::ModuleList film_params_;  // lang -> (gamma, beta) per block
  torch::nn::Embedding words_{nullptr};
  torch::Tensor positions_;      // bag only
  torch::nn::GRU gru_{nullptr};  // gru only
  torch::nn::Linear lang_fc_{nullptr};
  torch::nn::Linear visual_fc_{nullptr};
  torch::nn::Linear fuse_fc_{nullptr};
  torch::nn::Linear mean_fc_{nullptr};
  torch::Tensor log_std_;
  torch::Tensor proprio_scale_;
};
TORCH_MODULE(PolicyNet);

int64_t parameter_count(const torch::nn::Module& m);

// For RL from scratch: scales the action head's weights by `scale` and zeroes its bias, so an
// untrained policy's mean action is near zero and its exploration is the noise, not an
// arbitrary drift of the random network.
void quiet_action_head(PolicyNet& net, double scale = 0.1);

}  // namespace lfh::policy
