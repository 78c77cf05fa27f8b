#include "actor/network_policy.hpp"

#include <memory>
#include <random>

namespace lfh::actor {

BatchPolicy network_policy(policy::Inference& inference, std::string instruction, uint64_t noise_seed, bool explore) {
  auto rng = std::make_shared<std::mt19937_64>(noise_seed);
  return [&inference, instruction = std::move(instruction), rng, explore](
             const PolicyInput& in, std::vector<std::array<float, sim::kActionDim>>& actions,
             std::vector<float>& logprobs) {
    const size_t n = in.obs.size();
    std::vector<const uint8_t*> frames(n);
    std::vector<std::array<float, 4>> proprio(n);
    for (size_t b = 0; b < n; ++b) {
      frames[b] = in.obs[b]->rgb.data();
      proprio[b] = in.obs[b]->proprio;
    }
    std::vector<float> noise;
    if (explore) {
      std::normal_distribution<float> normal(0.f, 1.f);
      noise.resize(n * sim::kActionDim);
      for (auto& x : noise) x = normal(*rng);
    }
    std::vector<float> a, lp;
    inference.act(frames, proprio, instruction, noise, a, lp);
    for (size_t b = 0; b < n; ++b) {
      for (int k = 0; k < sim::kActionDim; ++k) actions[b][k] = a[b * sim::kActionDim + k];
      logprobs[b] = lp[b];
    }
  };
}

}  // namespace lfh::actor
