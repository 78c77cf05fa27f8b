#include "learner/loss.hpp"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lfh::learner {

std::vector<float> group_advantages(const std::vector<float>& rewards, double delta) {
  const size_t n = rewards.size();
  std::vector<float> adv(n, 0.f);
  if (n < 2) return adv;
  double mean = 0;
  for (float r : rewards) mean += r;
  mean /= static_cast<double>(n);
  double ss = 0;
  for (float r : rewards) ss += (r - mean) * (r - mean);
  const double sd = std::sqrt(ss / static_cast<double>(n - 1));
  for (size_t i = 0; i < n; ++i) adv[i] = static_cast<float>((rewards[i] - mean) / (sd + delta));
  return adv;
}

bool has_variance(const std::vector<float>& rewards) {
  if (rewards.size() < 2) return false;
  return std::any_of(rewards.begin(), rewards.end(), [&](float r) { return r != rewards[0]; });
}

Surrogate clipped_surrogate(const torch::Tensor& new_logprob, const torch::Tensor& old_logprob,
                            const torch::Tensor& adv, const ClipConfig& clip) {
  Surrogate s;
  const auto log_ratio = (new_logprob - old_logprob).clamp(-clip.log_ratio_limit, clip.log_ratio_limit);
  const auto ratio = torch::exp(log_ratio);
  const auto unclipped = -adv * ratio;
  const auto clipped = -adv * ratio.clamp(1.0 - clip.eps_low, 1.0 + clip.eps_high);
  auto loss = torch::max(unclipped, clipped);  // -min(rA, clip(r)A)
  s.clipped = clipped.gt(unclipped).detach();
  if (clip.dual_clip > 1) {
    const auto bound = -adv * clip.dual_clip;  // for A < 0 this is positive: the loss cannot exceed it
    const auto dual = adv.lt(0) & loss.gt(bound);
    loss = torch::where(adv.lt(0), torch::min(loss, bound), loss);
    s.dual_clipped = dual.detach();
  } else {
    s.dual_clipped = torch::zeros_like(s.clipped);
  }
  s.ratio = ratio.detach();
  s.loss = new_logprob.numel() > 0 ? loss.mean() : (new_logprob.sum() * 0.0);
  return s;
}

torch::Tensor k3_kl(const torch::Tensor& logprob, const torch::Tensor& ref_logprob) {
  if (logprob.numel() == 0) return logprob.sum() * 0.0;
  const auto d = (ref_logprob - logprob).clamp(-20.0, 20.0);
  return (torch::exp(d) - d - 1.0).mean();
}

torch::Tensor capped_hindsight(const torch::Tensor& hindsight_loss, double lambda, double cap) {
  return lambda * torch::clamp_max(hindsight_loss, cap);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace lfh::learner
