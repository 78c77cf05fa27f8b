#include "policy/inference.hpp"

#include <torch/torch.h>

#include <cstring>

#include "common/error.hpp"
#include "policy/checkpoint.hpp"
#include "policy/device.hpp"
#include "policy/network.hpp"
#include "policy/weights.hpp"

namespace lfh::policy {

struct Inference::Impl {
  PolicyNet net;
  Tokenizer tokenizer;
  torch::Device device;
  std::string instruction;  // tokens cached for the last instruction
  torch::Tensor tokens;
  Impl(PolicyNet n, const std::string& device_name)
      : net(std::move(n)), tokenizer(net->architecture()), device(device_for("actor.device", device_name)) {
    net->to(device);
    net->eval();
  }
};

Inference::Inference(std::unique_ptr<Impl> impl, uint64_t version)
    : impl_(std::move(impl)), version_(version), hash_(impl_->net->architecture().hash()) {}
Inference::~Inference() = default;

void Inference::check_device(const std::string& device) { device_for("actor.device", device); }

std::unique_ptr<Inference> Inference::from_weights(const PolicyWeights& w, const std::string& device) {
  return std::unique_ptr<Inference>(new Inference(std::make_unique<Impl>(network_from_weights(w), device), w.version));
}

std::unique_ptr<Inference> Inference::from_checkpoint(const std::string& path, const std::string& device) {
  policy::CheckpointMeta meta;
  PolicyNet net = policy::load_policy(path, &meta);
  return std::unique_ptr<Inference>(new Inference(std::make_unique<Impl>(std::move(net), device), meta.version));
}

void Inference::apply(const PolicyWeights& w) {
  apply_weights(w, impl_->net);
  version_ = w.version;
}

int Inference::image_size() const { return impl_->net->architecture().image_size; }
int Inference::action_dim() const { return impl_->net->architecture().action_dim; }

std::vector<float> Inference::stddev() const {
  const auto s = torch::exp(impl_->net->log_std()).to(torch::kCPU).contiguous();
  return {s.data_ptr<float>(), s.data_ptr<float>() + s.numel()};
}

void Inference::act(const std::vector<const uint8_t*>& frames, const std::vector<std::array<float, 4>>& proprio,
                    const std::string& instruction, const std::vector<float>& noise, std::vector<float>& actions,
                    std::vector<float>& logprobs) {
  torch::NoGradGuard ng;
  const int64_t B = static_cast<int64_t>(frames.size());
  const int64_t side = image_size(), A = action_dim();
  if (static_cast<int64_t>(proprio.size()) != B)
    throw Error("policy inference: " + std::to_string(B) + " frames, " + std::to_string(proprio.size()) +
                " proprio rows");
  if (!noise.empty() && static_cast<int64_t>(noise.size()) != B * A)
    throw Error("policy inference: noise has " + std::to_string(noise.size()) + " values for " + std::to_string(B * A));
  if (instruction != impl_->instruction || !impl_->tokens.defined()) {
    impl_->tokens = torch::tensor(impl_->tokenizer.encode(instruction)).unsqueeze(0).to(impl_->device);
    impl_->instruction = instruction;
  }
  auto f = torch::empty({B, side, side, 3}, torch::kUInt8);
  const size_t fb = size_t(side) * side * 3;
  for (int64_t b = 0; b < B; ++b) std::memcpy(f.data_ptr<uint8_t>() + b * fb, frames[b], fb);
  auto p = torch::empty({B, 4});
  for (int64_t b = 0; b < B; ++b) std::memcpy(p.data_ptr<float>() + b * 4, proprio[b].data(), 4 * sizeof(float));
  auto& net = impl_->net;
  const auto mean = net->mean(f.to(impl_->device), impl_->tokens.expand({B, -1}), p.to(impl_->device));
  torch::Tensor a = mean;
  if (!noise.empty()) {
    const auto eps = torch::from_blob(const_cast<float*>(noise.data()), {B, A}).to(impl_->device);
    a = mean + torch::exp(net->log_std()) * eps;
  }
  const auto lp = net->log_prob(mean, a).to(torch::kCPU).contiguous();
  a = a.to(torch::kCPU).contiguous();
  actions.assign(a.data_ptr<float>(), a.data_ptr<float>() + B * A);
  logprobs.assign(lp.data_ptr<float>(), lp.data_ptr<float>() + B);
}

}  // namespace lfh::policy
