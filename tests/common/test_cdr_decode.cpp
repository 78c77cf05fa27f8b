// cdr::decode reads exactly what Cyclone serializes for every topic type, and refuses
// truncated or garbled bytes without reading past them.
#include <catch2/catch.hpp>

#include <random>

#include "common/cdr_decode.hpp"
#include "common/dds.hpp"
#include "common/raw.hpp"
#include "common/topics.hpp"
#include "tests/support/process.hpp"
#include "tests/support/samples.hpp"

using namespace lfh;
using namespace std::chrono_literals;

namespace {

// The bytes Cyclone produces for `m`: written by a typed writer, taken by a raw reader of the
// same participant (local delivery, nothing leaves the process).
template <class Msg>
std::vector<uint8_t> serialized(Participant& p, const Msg& m) {
  RawReader r(p, topic_of<Msg>(), qos::recorder_reader(topic_of<Msg>()));
  Writer<Msg> w(p);
  w.write(m);
  for (int i = 0; i < 50; ++i)
    for (auto& s : r.take(20ms)) return s.cdr;
  FAIL("no sample");
  return {};
}

template <class Msg>
void check_type(Participant& p, const Msg& m) {
  const auto bytes = serialized(p, m);
  REQUIRE(cdr::decodable(bytes.data(), bytes.size()));
  CHECK(cdr::schema_version(bytes.data(), bytes.size()) == kSchemaVersion);
  Msg out;
  REQUIRE(cdr::decode(bytes.data(), bytes.size(), out));
  CHECK(out == m);
  // Every prefix short of the data is refused; none reads past its end (valgrind would say).
  // The encapsulation options' low two bits count the trailing padding, which is not data.
  const size_t data_end = bytes.size() - (bytes[3] & 0x3);
  for (size_t cut = 0; cut < data_end; cut += 1 + data_end / 97) {
    Msg partial;
    INFO("cut at " << cut << " of " << bytes.size());
    CHECK_FALSE(cdr::decode(bytes.data(), cut, partial));
  }
}

}  // namespace

TEST_CASE("decode matches Cyclone's serialization of every topic type", "[cdr]") {
  Domain d(test::on_domain(16));
  Participant p(d, "cdr");
  check_type(p, test::make_group(3, 3, 4, 1000));
  check_type(p, test::make_hindsight(3));
  check_type(p, test::make_weights(3, 777));
  check_type(p, test::make_status(3));
  WorkOrder order;
  order.experiment = "cdr";
  order.step = 7;
  order.min_version = 6;
  order.items = {{"actor1", {7340032, 7340034}}, {"actor2", {7340033}}, {"actor3", {}}};
  order.learner_id = "learner0";
  order.learner_started_ns = 123456789;
  order.created_ns = 987654321;
  check_type(p, order);
  check_type(p, TrajectoryGroup{});  // empty strings and sequences
}

TEST_CASE("garbled bytes are refused or decoded without a crash", "[cdr]") {
  Domain d(test::on_domain(16));
  Participant p(d, "cdr.garble");
  auto bytes = serialized(p, test::make_group(4, 2, 2, 100));
  std::mt19937 rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    auto b = bytes;
    for (int k = 0; k < 4; ++k) b[4 + rng() % (b.size() - 4)] = static_cast<uint8_t>(rng());
    TrajectoryGroup out;
    (void)cdr::decode(b.data(), b.size(), out);  // may succeed with other values; must not crash
  }
  bytes[1] = 0x07;  // XCDR2 header: not for this decoder
  CHECK_FALSE(cdr::decodable(bytes.data(), bytes.size()));
}
