// C++ <-> generated C conversions keep every field of every topic type.
#include <catch2/catch.hpp>

#include "common/messages_dds.hpp"
#include "tests/support/samples.hpp"

using namespace lfh;

namespace {
template <class Msg>
Msg round_trip(const Msg& in) {
  Arena arena;
  typename CType<Msg>::type c{};
  to_c(in, c, arena);
  Msg out;
  from_c(c, out);
  return out;
}
}  // namespace

TEST_CASE("every topic type survives to_c/from_c unchanged", "[messages]") {
  const auto g = test::make_group(5, 3, 4);
  CHECK(round_trip(g) == g);
  const auto h = test::make_hindsight(5);
  CHECK(round_trip(h) == h);
  const auto w = test::make_weights(5);
  CHECK(round_trip(w) == w);
  const auto s = test::make_status(5);
  CHECK(round_trip(s) == s);
}

TEST_CASE("equality sees a change deep inside a group", "[messages]") {
  auto g = test::make_group(5, 3, 4);
  auto g2 = g;
  g2.trajectories[2].steps[3].state.touching[1] = 0;
  CHECK_FALSE(round_trip(g2) == g);
  g2 = g;
  g2.trajectories[1].relabel_frames[0].data.back() ^= 1;
  CHECK_FALSE(round_trip(g2) == g);
}

TEST_CASE("empty strings and sequences convert", "[messages]") {
  TrajectoryGroup g;
  g.trajectories.resize(2);
  CHECK(round_trip(g) == g);
}

TEST_CASE("the weights checksum is FNV-1a 64", "[messages]") {
  const uint8_t a[] = {'a'};
  CHECK(fnv1a64(a, 1) == 0xaf63dc4c8601ec8cull);
  CHECK(fnv1a64(nullptr, 0) == 0xcbf29ce484222325ull);
}

TEST_CASE("relabel modes read back from their names; an unknown one is refused by name", "[messages]") {
  for (auto m : {RelabelMode::Lfh, RelabelMode::RephraseOnly, RelabelMode::RewardOnly, RelabelMode::RandomReward})
    CHECK(relabel_mode_from_string(to_string(m)) == m);
  CHECK_THROWS_WITH(relabel_mode_from_string("hindsight"), Catch::Contains("unknown relabel mode 'hindsight'"));
  CHECK(fnv1a64_hex("a") == "af63dc4c8601ec8c");
}
