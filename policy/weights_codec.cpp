#include "policy/weights_codec.hpp"

#include <torch/torch.h>

#include <cstring>
#include <map>
#include <span>
#include <string>

#include "common/error.hpp"

namespace lfh::policy {
namespace {

constexpr char kMagic[4] = {'L', 'F', 'H', 'W'};
constexpr uint32_t kFormatVersion = 1;

std::vector<std::pair<std::string, torch::Tensor>> named_tensors(const torch::nn::Module& m) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& p : m.named_parameters(true)) out.emplace_back(p.key(), p.value());
  for (const auto& b : m.named_buffers(true)) out.emplace_back(b.key(), b.value());
  return out;
}

template <class T>
void put(std::vector<uint8_t>& out, T v) {
  const auto* p = reinterpret_cast<const uint8_t*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}

struct Cursor {
  std::span<const uint8_t> b;
  size_t i = 0;
  template <class T>
  T get(const char* what) {
    if (b.size() - i < sizeof(T))
      throw Error("policy weights: truncated at offset " + std::to_string(i) + " reading " + what);
    T v;
    std::memcpy(&v, b.data() + i, sizeof(T));
    i += sizeof(T);
    return v;
  }
  const uint8_t* take(size_t n, const std::string& what) {
    if (b.size() - i < n) throw Error("policy weights: truncated at offset " + std::to_string(i) + " reading " + what);
    const uint8_t* p = b.data() + i;
    i += n;
    return p;
  }
};

std::string shape_text(const std::vector<int64_t>& s) {
  std::string t = "[";
  for (size_t k = 0; k < s.size(); ++k) t += (k ? ", " : "") + std::to_string(s[k]);
  return t + "]";
}

}  // namespace

std::vector<uint8_t> encode_parameters(const torch::nn::Module& module) {
  const auto tensors = named_tensors(module);
  std::vector<uint8_t> out(kMagic, kMagic + 4);
  put<uint32_t>(out, kFormatVersion);
  put<uint32_t>(out, static_cast<uint32_t>(tensors.size()));
  for (const auto& [name, t] : tensors) {
    const torch::Tensor c = t.detach().to(torch::kCPU, torch::kFloat32).contiguous();
    put<uint32_t>(out, static_cast<uint32_t>(name.size()));
    out.insert(out.end(), name.begin(), name.end());
    put<uint32_t>(out, static_cast<uint32_t>(c.dim()));
    for (int64_t d : c.sizes()) put<int64_t>(out, d);
    const auto* p = reinterpret_cast<const uint8_t*>(c.data_ptr<float>());
    out.insert(out.end(), p, p + c.numel() * sizeof(float));
  }
  return out;
}

void decode_parameters(std::span<const uint8_t> bytes, torch::nn::Module& module) {
  Cursor c{bytes};
  const uint8_t* magic = c.take(4, "the magic");
  if (std::memcmp(magic, kMagic, 4) != 0)
    throw Error("policy weights: not an lfh parameter blob (bad magic at offset 0)");
  const uint32_t version = c.get<uint32_t>("the format version");
  if (version != kFormatVersion)
    throw Error("policy weights: format version " + std::to_string(version) + ", this build reads " +
                std::to_string(kFormatVersion));
  const uint32_t count = c.get<uint32_t>("the tensor count");

  std::map<std::string, torch::Tensor> targets;
  for (auto& [name, t] : named_tensors(module)) targets[name] = t;
  // Decode everything first: the module changes only when every tensor fits.
  std::vector<std::pair<torch::Tensor, torch::Tensor>> copies;
  for (uint32_t k = 0; k < count; ++k) {
    const uint32_t len = c.get<uint32_t>("a tensor name length");
    const std::string name(reinterpret_cast<const char*>(c.take(len, "a tensor name")), len);
    const uint32_t ndim = c.get<uint32_t>("a tensor rank");
    if (ndim > 8) throw Error("policy weights: tensor '" + name + "' claims rank " + std::to_string(ndim));
    std::vector<int64_t> shape(ndim);
    int64_t numel = 1;
    for (auto& d : shape) {
      d = c.get<int64_t>("a dimension");
      if (d < 0 || d > (int64_t{1} << 32))
        throw Error("policy weights: tensor '" + name + "' has dimension " + std::to_string(d));
      numel *= d;
    }
    const uint8_t* data = c.take(static_cast<size_t>(numel) * sizeof(float), "the data of '" + name + "'");
    auto it = targets.find(name);
    if (it == targets.end()) throw Error("policy weights: tensor '" + name + "' is not in this network");
    const auto want = it->second.sizes().vec();
    if (want != shape)
      throw Error("policy weights: tensor '" + name + "' has shape " + shape_text(shape) + ", this network's is " +
                  shape_text(want));
    torch::Tensor src = torch::from_blob(const_cast<uint8_t*>(data), shape, torch::kFloat32).clone();
    copies.emplace_back(it->second, src);
    targets.erase(it);
  }
  if (!targets.empty())
    throw Error("policy weights: tensor '" + targets.begin()->first + "' of this network is missing");
  if (c.i != bytes.size())
    throw Error("policy weights: " + std::to_string(bytes.size() - c.i) + " trailing bytes at offset " +
                std::to_string(c.i));
  torch::NoGradGuard no_grad;
  for (auto& [dst, src] : copies) dst.copy_(src.to(dst.dtype()));
}

}  // namespace lfh::policy
