// The policy as a process that does not include torch sees it (the actor, lfh-eval): one
// batched decision for B observations under one instruction. Torch stays behind this header.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/messages.hpp"

namespace lfh::policy {

class Inference {
 public:
  // From a PolicyWeights sample (its architecture and parameters) or a checkpoint directory,
  // running on `device` (actor.device: cpu, cuda, cuda:N). Throws lfh::Error for a CUDA device
  // this LibTorch or host does not have, naming the setting.
  static std::unique_ptr<Inference> from_weights(const PolicyWeights& w, const std::string& device = "cpu");
  static std::unique_ptr<Inference> from_checkpoint(const std::string& path, const std::string& device = "cpu");
  ~Inference();
  // Throws lfh::Error, naming actor.device, for a device this LibTorch or host does not have.
  static void check_device(const std::string& device);

  // Takes a newer sample's parameters. Throws lfh::Error (keeping the current ones) on a
  // checksum or architecture mismatch.
  void apply(const PolicyWeights& w);

  uint64_t version() const { return version_; }
  const std::string& architecture_hash() const { return hash_; }
  int image_size() const;
  int action_dim() const;
  std::vector<float> stddev() const;

  // frames: B pointers to image_size^2 * 3 bytes (top row first); proprio: B x 4. noise: B x A
  // standard-normal draws, or empty for the mean action (evaluation). Fills actions (B x A) with
  // mean + std * noise and logprobs (B) with the exact log-density of those actions. Throws
  // lfh::Error for an instruction the tokenizer refuses.
  void act(const std::vector<const uint8_t*>& frames, const std::vector<std::array<float, 4>>& proprio,
           const std::string& instruction, const std::vector<float>& noise, std::vector<float>& actions,
           std::vector<float>& logprobs);

 private:
  struct Impl;
  explicit Inference(std::unique_ptr<Impl> impl, uint64_t version);
  std::unique_ptr<Impl> impl_;
  uint64_t version_ = 0;
  std::string hash_;
};

}  // namespace lfh::policy
