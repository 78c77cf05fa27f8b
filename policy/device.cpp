#include "policy/device.hpp"

#include <torch/cuda.h>

#include "common/error.hpp"

namespace lfh::policy {

torch::Device device_for(const std::string& setting, const std::string& value) {
  const torch::Device d(value);
  if (!d.is_cuda()) return d;
  if (!torch::cuda::is_available())
    throw Error(setting + " is '" + value +
                "' but this LibTorch sees no CUDA device (torch::cuda::is_available() is false; Debian's LibTorch "
                "is CPU-only): set " +
                setting + ": cpu, or build lfh against a CUDA LibTorch on a GPU host " +
                "(cmake -DTorch_DIR=<libtorch>/share/cmake/Torch)");
  if (d.has_index() && d.index() >= static_cast<int>(torch::cuda::device_count()))
    throw Error(setting + " is '" + value + "' but only " + std::to_string(torch::cuda::device_count()) +
                " CUDA device(s) are visible");
  return d;
}

}  // namespace lfh::policy
