#include "learner/value.hpp"

#include <torch/torch.h>

namespace lfh::learner {

ValueHeadImpl::ValueHeadImpl(int64_t hidden) {
  fc_ = register_module("fc", torch::nn::Linear(hidden, hidden));
  out_ = register_module("out", torch::nn::Linear(hidden, 1));
  torch::NoGradGuard ng;
  out_->weight.zero_();
  out_->bias.zero_();
}

torch::Tensor ValueHeadImpl::forward(const torch::Tensor& trunk) {
  return out_->forward(torch::relu(fc_->forward(trunk))).squeeze(-1);
}

Gae gae(const std::vector<float>& values, float reward, double gamma, double lambda) {
  const size_t n = values.size();
  Gae g;
  g.advantages.resize(n);
  g.returns.resize(n);
  double next_value = 0, acc = 0;
  for (size_t k = n; k-- > 0;) {
    const double r = k + 1 == n ? reward : 0.0;
    const double delta = r + gamma * next_value - values[k];
    acc = delta + gamma * lambda * acc;
    g.advantages[k] = static_cast<float>(acc);
    g.returns[k] = static_cast<float>(acc + values[k]);
    next_value = values[k];
  }
  return g;
}

}  // namespace lfh::learner
