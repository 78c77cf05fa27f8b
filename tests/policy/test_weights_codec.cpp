// Policy parameters survive encode/decode exactly, and every mismatch is refused by name with
// the network left as it was.
#include <catch2/catch.hpp>
#include <torch/torch.h>

#include "common/error.hpp"
#include "policy/weights_codec.hpp"

using namespace lfh;
using Catch::Contains;

namespace {
struct Net : torch::nn::Module {
  explicit Net(int hidden = 8) {
    conv = register_module("conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(3, 4, 3)));
    fc = register_module("fc", torch::nn::Linear(16, hidden));
    log_std = register_parameter("log_std", torch::full({4}, -1.0));
    register_buffer("steps", torch::zeros({1}));
  }
  torch::nn::Conv2d conv{nullptr};
  torch::nn::Linear fc{nullptr};
  torch::Tensor log_std;
};

bool same(torch::nn::Module& a, torch::nn::Module& b) {
  auto pa = a.named_parameters(), pb = b.named_parameters();
  for (const auto& p : pa)
    if (!torch::equal(p.value(), pb[p.key()])) return false;
  return true;
}
}  // namespace

TEST_CASE("parameters round-trip bit for bit", "[policy]") {
  torch::manual_seed(1);
  Net a;
  torch::manual_seed(2);
  Net b;
  REQUIRE_FALSE(same(a, b));
  const auto bytes = policy::encode_parameters(a);
  policy::decode_parameters(bytes, b);
  CHECK(same(a, b));
  CHECK(policy::encode_parameters(b) == bytes);
}

TEST_CASE("a blob from another architecture is refused by name, the network unchanged", "[policy]") {
  Net small(8), big(9);
  const auto bytes = policy::encode_parameters(big);
  const auto before = policy::encode_parameters(small);
  CHECK_THROWS_WITH(policy::decode_parameters(bytes, small),
                    Contains("'fc.weight'") && Contains("[9, 16]") && Contains("[8, 16]"));
  CHECK(policy::encode_parameters(small) == before);
}

TEST_CASE("truncated, foreign and padded blobs are refused", "[policy]") {
  Net n;
  auto bytes = policy::encode_parameters(n);
  auto cut = bytes;
  cut.resize(bytes.size() - 3);
  CHECK_THROWS_WITH(policy::decode_parameters(cut, n), Contains("truncated at offset"));
  auto foreign = bytes;
  foreign[0] = 'X';
  CHECK_THROWS_WITH(policy::decode_parameters(foreign, n), Contains("bad magic"));
  auto padded = bytes;
  padded.push_back(0);
  CHECK_THROWS_WITH(policy::decode_parameters(padded, n), Contains("trailing bytes"));
}
