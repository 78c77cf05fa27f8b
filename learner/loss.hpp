// The loss terms of GRPO and hindsight GRPO (docs/ARCHITECTURE.md, learner, states them).
// Every loss is a quantity to minimise. Pure functions of tensors: the update, `lfh-learner
// loss` and the tests all call these, so there is one place where the math lives.
#pragma once

#include <torch/types.h>

#include <vector>

namespace lfh::learner {

struct ClipConfig {
  double eps_low = 0.2;
  double eps_high = 0.2;
  double dual_clip = 0;         // > 1: bound -r*A at -c*A for A < 0 (PPO dual clip); 0: off
  double log_ratio_limit = 20;  // log-ratio clamped to +-limit before exp
};

// A_i = (R_i - mean) / (std + delta), std the sample (N-1) standard deviation.
std::vector<float> group_advantages(const std::vector<float>& rewards, double delta = 1e-6);
// False for a group whose rewards are all equal (or that has fewer than two): it carries no
// gradient and adds no samples.
bool has_variance(const std::vector<float>& rewards);

struct Surrogate {
  torch::Tensor loss;          // scalar: token-mean over the given samples of -min(r A, clip(r) A)
  torch::Tensor ratio;         // [N], detached
  torch::Tensor clipped;       // [N] bool: the clipped branch was taken (its gradient is zero)
  torch::Tensor dual_clipped;  // [N] bool: the dual-clip bound was taken
};
// new_logprob carries the gradient; old_logprob and adv are data. N = 0 gives a zero loss.
Surrogate clipped_surrogate(const torch::Tensor& new_logprob, const torch::Tensor& old_logprob,
                            const torch::Tensor& adv, const ClipConfig& clip);

// k3 ("low_var_kl") estimator of KL(pi || ref), token-mean: exp(ref - lp) - (ref - lp) - 1.
torch::Tensor k3_kl(const torch::Tensor& logprob, const torch::Tensor& ref_logprob);

// lambda * min(L_H, c): the cap on one micro batch's hindsight term.
torch::Tensor capped_hindsight(const torch::Tensor& hindsight_loss, double lambda, double cap);

// The q-quantile (linear interpolation) of values; NaN when empty.
double quantile(std::vector<double> values, double q);

}  // namespace lfh::learner
