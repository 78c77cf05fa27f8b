#include "learner/exploration.hpp"

#include <torch/torch.h>

#include <cmath>
#include <string>

#include "common/error.hpp"
#include "policy/weights_codec.hpp"

namespace lfh::learner {

policy::PolicyNet with_exploration_std(policy::PolicyNet& net, double std) {
  policy::Architecture a = net->architecture();
  if (!(std > 0) || !std::isfinite(std))
    throw Error("exploration std must be a positive number, not " + std::to_string(std));
  if (std::log(std) < a.log_std_min)
    throw Error("exploration std " + std::to_string(std) + " is below the architecture's floor " +
                std::to_string(std::exp(a.log_std_min)) + " (policy.log_std_min " + std::to_string(a.log_std_min) +
                ")");
  a.log_std = std::log(std);
  policy::PolicyNet out(a);
  policy::decode_parameters(policy::encode_parameters(*net), *out);
  torch::NoGradGuard no_grad;
  out->named_parameters()["log_std"].fill_(a.log_std);
  return out;
}

double exploration_std(const policy::PolicyNet& net) {
  torch::NoGradGuard no_grad;
  return std::exp(net->log_std()[0].item<double>());
}

bool same_exploration_std(double a, double b) { return std::abs(std::log(a) - std::log(b)) <= 1e-4; }

}  // namespace lfh::learner
