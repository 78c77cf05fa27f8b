// PPO's critic (learner.algorithm = ppo or lfh-ppo): a value head on the policy's trunk and the GAE
// advantages it gives. The head lives in the learner only — actors never need it, so
// PolicyWeights and the policy checkpoint format stay as they are; it is saved beside the
// policy in each checkpoint (value.lfhw).
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/linear.h>

#include <vector>

namespace lfh::learner {

// Trunk features [B, hidden] -> V(o, g) [B]. Its last layer starts at zero, so an untrained
// critic predicts 0 and the first advantages are the discounted returns themselves.
class ValueHeadImpl : public torch::nn::Module {
 public:
  explicit ValueHeadImpl(int64_t hidden);
  torch::Tensor forward(const torch::Tensor& trunk);

 private:
  torch::nn::Linear fc_{nullptr}, out_{nullptr};
};
TORCH_MODULE(ValueHead);

// One trajectory's GAE(gamma, lambda) advantages and return targets. The reward is terminal
// (the trajectory's R, received after its last step), so r_t = 0 before it; values[t] = V(o_t),
// and the value after the last step is 0 (the episode ended).
struct Gae {
  std::vector<float> advantages, returns;  // returns = advantages + values
};
Gae gae(const std::vector<float>& values, float reward, double gamma, double lambda);

}  // namespace lfh::learner
