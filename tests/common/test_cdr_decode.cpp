// cdr::decode reads exactly what Cyclone serializes for every topic type, and refuses
// truncated or garbled bytes without reading past them.
#include <catch2/catch.hpp>

#include <filesystem>
#include <random>

#include <unistd.h>

#include "common/cdr_decode.hpp"
#include "common/cdr_encode.hpp"
#include "common/dds.hpp"
#include "common/error.hpp"
#include "common/mcap.hpp"
#include "common/raw.hpp"
#include "common/read_recording.hpp"
#include "common/recording.hpp"
#include "common/topics.hpp"
#include "lfh_idl_text.hpp"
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
  CHECK(cdr::encode(m) == bytes);  // the encoder writes what Cyclone writes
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

TEST_CASE("a recording of another schema version is refused by name; a mixed one keeps its own", "[cdr]") {
  Domain d(test::on_domain(16));
  Participant p(d, "cdr");
  TrajectoryGroup ours = test::make_group(1, 2, 4, 1001);
  // A version-2 group in version 2's layout: no human marks, incarnation or settings.
  TrajectoryGroup old = ours;
  old.schema_version = 2;
  old.group_id = "old-group";
  old.incarnation.clear();
  old.settings.clear();
  for (auto& t : old.trajectories)
    for (auto& s : t.steps) s.human = false;
  const auto ours_bytes = serialized(p, ours), old_bytes = cdr::encode(old, 2);
  TrajectoryGroup read_old;
  REQUIRE(cdr::decode(old_bytes.data(), old_bytes.size(), read_old));  // read in its own layout
  CHECK(read_old == old);
  const auto dir = std::filesystem::temp_directory_path() / ("lfh-schema-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, const std::vector<const std::vector<uint8_t>*>& messages) {
    const std::string path = (dir / name).string();
    mcap::Writer w(path);
    const uint16_t c = w.add_channel(w.add_schema("lfh::TrajectoryGroup", "omgidl", "module lfh {};"),
                                     topic_info(TopicId::TrajectoryGroup).name, "cdr", {});
    for (const auto* m : messages) w.write(c, 1, 1, m->data(), m->size());
    w.close();
    return path;
  };
  const std::string old_only = write("old.mcap", {&old_bytes, &old_bytes});
  const std::string mixed = write("mixed.mcap", {&old_bytes, &ours_bytes});
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(read_recording(old_only), Contains(old_only) && Contains("schema version 2") &&
                                                  Contains("reads version " + std::to_string(kSchemaVersion)));
  const Recorded r = read_recording(mixed);
  REQUIRE(r.groups.size() == 1);
  CHECK(r.groups[0].group_id == ours.group_id);
  CHECK(r.skipped == 1);

  // lfh-upgrade's rewrite: the old messages read back as this build's, everything else equal.
  const std::string upgraded = (dir / "upgraded.mcap").string();
  const auto u = recording::upgrade(mixed, upgraded);
  CHECK(u.upgraded == 1);
  CHECK(u.unchanged == 1);
  const Recorded back = read_recording(upgraded);
  REQUIRE(back.groups.size() == 2);
  CHECK(back.skipped == 0);
  TrajectoryGroup expected = old;
  expected.schema_version = kSchemaVersion;
  CHECK(back.groups[0] == expected);
  CHECK(back.groups[1] == ours);
  // A newer version than this build's is refused by name, and no half file is left.
  TrajectoryGroup newer = ours;
  newer.schema_version = kSchemaVersion + 1;
  const auto newer_bytes = serialized(p, newer);
  const std::string future = write("future.mcap", {&newer_bytes});
  const std::string none = (dir / "none.mcap").string();
  CHECK_THROWS_WITH(recording::upgrade(future, none),
                    Contains("schema version " + std::to_string(kSchemaVersion + 1)) && Contains("cannot upgrade"));
  CHECK_FALSE(std::filesystem::exists(none));
  std::filesystem::remove_all(dir);
}

TEST_CASE("a channel without a schema (MCAP's schema id 0) is upgraded and replayed", "[cdr]") {
  Domain d(test::on_domain(16));
  Participant p(d, "cdr0");
  TrajectoryGroup old = test::make_group(2, 2, 3, 1002);
  old.schema_version = 2;
  old.incarnation.clear();
  old.settings.clear();
  for (auto& t : old.trajectories)
    for (auto& s : t.steps) s.human = false;
  const auto old_bytes = cdr::encode(old, 2);
  const auto dir = std::filesystem::temp_directory_path() / ("lfh-schema0-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string in = (dir / "noschema.mcap").string();
  {
    mcap::Writer w(in);
    const uint16_t g = w.add_channel(0, topic_info(TopicId::TrajectoryGroup).name, "cdr", {});
    const uint16_t o = w.add_channel(0, "/camera/notes", "json", {});
    const std::string note = "{}";
    w.write(g, 1, 1, old_bytes.data(), old_bytes.size());
    w.write(o, 2, 2, reinterpret_cast<const uint8_t*>(note.data()), note.size());
    w.close();
  }
  const std::string out = (dir / "upgraded.mcap").string();
  const auto u = recording::upgrade(in, out);
  CHECK(u.upgraded == 1);
  CHECK(u.unchanged == 1);
  {
    mcap::Reader r(out);
    mcap::Message m;
    while (r.next(m)) {
    }
    REQUIRE(r.channels().size() == 2);
    for (const auto& [id, ch] : r.channels()) {
      if (ch.topic == "/camera/notes") {
        CHECK(ch.schema_id == 0);  // stays without one
      } else {
        REQUIRE(r.schemas().count(ch.schema_id) == 1);  // an lfh topic gets this build's IDL
        CHECK(r.schemas().at(ch.schema_id).data == kIdlText);
      }
    }
  }
  const Recorded back = read_recording(out);
  REQUIRE(back.groups.size() == 1);
  CHECK(back.groups[0].group_id == old.group_id);
  CHECK(back.skipped == 1);

  // Replayed: the upgraded group goes out (no reader is waited for), the other channel is skipped.
  recording::ReplayOptions ro;
  ro.path = out;
  ro.rate = 0;
  ro.wait_readers = 0;
  const auto res = recording::replay(p, ro, nullptr, {});
  CHECK(res.messages == 1);
  CHECK(res.skipped == 1);
  CHECK_FALSE(res.problem);
  // And the file as it was (a schema-less lfh channel of an old version): each message published
  // or skipped by name (Cyclone may refuse the old layout), never an exception.
  recording::ReplayResult raw;
  ro.path = in;
  REQUIRE_NOTHROW(raw = recording::replay(p, ro, nullptr, {}));
  CHECK(raw.messages + raw.skipped == 2);
  std::filesystem::remove_all(dir);
}
