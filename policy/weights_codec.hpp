// Policy parameters <-> the bytes of a PolicyWeights sample.
//
// Format (little-endian): "LFHW", uint32 version (1), uint32 count, then per tensor:
// uint32 name length, name, uint32 ndim, int64 dims[ndim], float32 data[numel]. Parameters and
// buffers in the module's registration order. Plain and stable, unlike torch::save's archive,
// so an actor can check every name and shape before it touches its network.
#pragma once

#include <torch/nn/module.h>

#include <cstdint>
#include <span>
#include <vector>

namespace lfh::policy {

std::vector<uint8_t> encode_parameters(const torch::nn::Module& module);

// Copies the encoded tensors into `module`. Throws lfh::Error naming the first missing, extra,
// or differently shaped tensor, or the offset of a malformed record; on error `module` is
// left unchanged.
// A span: a checkpoint file's bytes decode where they were read, a sample's where they arrived.
void decode_parameters(std::span<const uint8_t> bytes, torch::nn::Module& module);

}  // namespace lfh::policy
