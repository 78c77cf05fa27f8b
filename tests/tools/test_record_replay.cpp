// lfh-record and lfh-replay as separate processes: byte-identical round trips, clean shutdown,
// truncated and garbage files, and interoperability with the standard MCAP reader (npm).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "common/dds.hpp"
#include "common/mcap.hpp"
#include "common/topics.hpp"
#include "tests/support/process.hpp"
#include "tests/support/samples.hpp"

using namespace lfh;
using namespace std::chrono_literals;
using Catch::Contains;

namespace {

const std::string kStreams = "TrajectoryGroup,HindsightGroup,PolicyWeights";

std::vector<std::string> record_cmd(uint32_t domain, const std::string& exp, const std::string& out,
                                    const std::string& extra_count) {
  std::vector<std::string> v = {test::bin("lfh-record"),
                                "--domain",
                                std::to_string(domain),
                                "--experiment",
                                exp,
                                "-o",
                                out,
                                "--topics",
                                kStreams};
  if (!extra_count.empty()) {
    v.push_back("--count");
    v.push_back(extra_count);
  }
  return v;
}

struct Published {
  std::vector<TrajectoryGroup> groups;
  std::vector<HindsightGroup> hinds;
  std::vector<PolicyWeights> weights;
  size_t total() const { return groups.size() + hinds.size() + weights.size(); }
};

// Publishes 3 groups, 3 hindsight groups and 1 weights sample once the recorder listens.
Published publish_into(Participant& p) {
  Writer<TrajectoryGroup> wg(p);
  Writer<HindsightGroup> wh(p);
  Writer<PolicyWeights> ww(p);
  REQUIRE(wg.wait_for_readers(1, 20s));
  REQUIRE(wh.wait_for_readers(1, 20s));
  REQUIRE(ww.wait_for_readers(1, 20s));
  Published out;
  for (uint64_t i = 0; i < 3; ++i) {
    out.groups.push_back(test::make_group(50 + i, 4, 6));
    wg.write(out.groups.back());
    out.hinds.push_back(test::make_hindsight(50 + i));
    wh.write(out.hinds.back());
  }
  out.weights.push_back(test::make_weights(9, 200000));
  ww.write(out.weights.back());
  for (dds_entity_t w : {wg.handle(), wh.handle(), ww.handle()}) dds_wait_for_acks(w, DDS_SECS(10));
  return out;
}

std::map<std::string, std::vector<mcap::Message>> by_topic(const std::string& path, mcap::Reader** keep = nullptr) {
  mcap::Reader r(path);
  std::map<std::string, std::vector<mcap::Message>> out;
  mcap::Message m;
  while (r.next(m)) out[r.channels().at(m.channel_id).topic].push_back(m);
  REQUIRE_FALSE(r.problem());
  REQUIRE(r.complete());
  return out;
}

std::string path_of(const std::string& name) { return test::scratch_dir() + "/" + name; }

// A recording made by lfh-record, shared by the test cases below (made once per process).
struct Fixture {
  std::string path;
  Published published;
};

const Fixture& recorded() {
  static const Fixture f = [] {
    Fixture fx;
    fx.path = path_of("a.mcap");
    const uint32_t domain = 21;
    test::Process rec(record_cmd(domain, "rec.a", fx.path, "7"));
    Domain d(test::on_domain(domain));
    Participant p(d, "rec.a");
    fx.published = publish_into(p);
    const int rc = rec.wait(30s);
    INFO(rec.err());
    REQUIRE(rc == 0);
    return fx;
  }();
  return f;
}

}  // namespace

TEST_CASE("lfh-record stores every sample it was sent", "[record]") {
  const Fixture& f = recorded();
  auto topics = by_topic(f.path);
  REQUIRE(topics["lfh/TrajectoryGroup"].size() == 3);
  REQUIRE(topics["lfh/HindsightGroup"].size() == 3);
  REQUIRE(topics["lfh/PolicyWeights"].size() == 1);
  for (const auto& m : topics["lfh/TrajectoryGroup"]) {
    CHECK(m.publish_time > 0);
    CHECK(m.log_time >= m.publish_time);
    CHECK(m.data.size() > 4 * 6 * 64 * 64 * 3);  // the frames are in there
  }
  mcap::Reader r(f.path);
  REQUIRE(r.schemas().size() == 0);  // nothing read yet: schemas come with the stream
  mcap::Message m;
  REQUIRE(r.next(m));
  CHECK(r.schemas().size() == 3);
  CHECK(r.channels().at(0).metadata.at("partition") == "rec.a");
  CHECK(r.channels().at(0).message_encoding == "cdr");
  CHECK(r.schemas().begin()->second.encoding == "omgidl");
  CHECK_THAT(r.schemas().begin()->second.data, Contains("struct TrajectoryGroup"));
}

TEST_CASE("record -> replay -> record gives byte-identical payloads and timestamps", "[record]") {
  const Fixture& f = recorded();
  const uint32_t domain = 22;
  const std::string b = path_of("b.mcap");
  test::Process rec(record_cmd(domain, "rec.b", b, std::to_string(f.published.total())));
  std::string out, err;
  const int rc = test::run(
      {test::bin("lfh-replay"), "--domain", std::to_string(domain), "--experiment", "rec.b", f.path, "--fast"}, &out,
      &err, 60s);
  INFO(err);
  REQUIRE(rc == 0);
  REQUIRE(rec.wait(30s) == 0);
  auto first = by_topic(f.path), second = by_topic(b);
  REQUIRE(first.size() == 3);
  for (const auto& [topic, msgs] : first) {
    INFO(topic);
    REQUIRE(second[topic].size() == msgs.size());
    for (size_t i = 0; i < msgs.size(); ++i) {
      CHECK(second[topic][i].data == msgs[i].data);
      CHECK(second[topic][i].publish_time == msgs[i].publish_time);
    }
  }
}

TEST_CASE("replay at recorded speed keeps the recorded spacing", "[record]") {
  // A file whose two messages are 1.5 s apart in log time, replayed at 1x and at 3x.
  const Fixture& f = recorded();
  auto topics = by_topic(f.path);
  const std::string spaced = path_of("spaced.mcap");
  {
    mcap::Writer w(spaced);
    mcap::Reader r(f.path);
    mcap::Message m;
    do REQUIRE(r.next(m));
    while (r.channels().at(m.channel_id).topic != "lfh/TrajectoryGroup");
    const auto& ch = r.channels().at(m.channel_id);
    const auto& schema = r.schemas().at(ch.schema_id);
    const uint16_t c = w.add_channel(w.add_schema(schema.name, schema.encoding, schema.data), ch.topic,
                                     ch.message_encoding, ch.metadata);
    w.write(c, 1'000'000'000, m.publish_time, m.data.data(), m.data.size());
    w.write(c, 2'500'000'000, m.publish_time, m.data.data(), m.data.size());
  }
  const uint32_t domain = 23;
  Domain d(test::on_domain(domain));
  Participant p(d, "rec.speed");
  Reader<TrajectoryGroup> r(p);
  for (double rate : {1.0, 3.0}) {
    test::Process replay({test::bin("lfh-replay"), "--domain", std::to_string(domain), "--experiment", "rec.speed",
                          spaced, "--rate", std::to_string(rate)});
    std::vector<std::chrono::steady_clock::time_point> arrivals;
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (arrivals.size() < 2 && std::chrono::steady_clock::now() < deadline)
      for (auto& g : r.take(10ms)) {
        (void)g;
        arrivals.push_back(std::chrono::steady_clock::now());
      }
    const int rc = replay.wait(20s);
    INFO(replay.err());
    REQUIRE(rc == 0);
    REQUIRE(arrivals.size() == 2);
    const double gap = std::chrono::duration<double>(arrivals[1] - arrivals[0]).count();
    INFO("rate " << rate << " gap " << gap);
    CHECK(gap == Approx(1.5 / rate).margin(0.25));
  }
}

TEST_CASE("a truncated recording replays up to the cut and reports it", "[record]") {
  const Fixture& f = recorded();
  // Re-write the recording with one message per chunk, so the cut's position says exactly how
  // many messages are complete before it.
  const std::string one = path_of("one-per-chunk.mcap");
  std::vector<uint64_t> ends;
  {
    mcap::Reader r(f.path);
    mcap::Writer w(one);
    std::map<uint16_t, uint16_t> channel_map;
    mcap::Message m;
    while (r.next(m)) {
      if (!channel_map.count(m.channel_id)) {
        const auto& ch = r.channels().at(m.channel_id);
        const auto& s = r.schemas().at(ch.schema_id);
        channel_map[m.channel_id] =
            w.add_channel(w.add_schema(s.name, s.encoding, s.data), ch.topic, ch.message_encoding, ch.metadata);
      }
      w.write(channel_map[m.channel_id], m.log_time, m.publish_time, m.data.data(), m.data.size());
      w.flush();
      ends.push_back(w.bytes_written());
    }
  }
  REQUIRE(ends.size() == 7);
  const size_t keep = 4;                      // messages 0..3 complete
  const uint64_t cut = ends[keep - 1] + 100;  // inside message 4's chunk
  const std::string cut_path = path_of("cut.mcap");
  std::filesystem::copy_file(one, cut_path, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(cut_path, cut);

  const uint32_t domain = 24;
  Domain d(test::on_domain(domain));
  Participant p(d, "rec.cut");
  Reader<TrajectoryGroup> rg(p);
  Reader<HindsightGroup> rh(p);
  Reader<PolicyWeights> rw(p);
  std::string out, err;
  const int rc = test::run(
      {test::bin("lfh-replay"), "--domain", std::to_string(domain), "--experiment", "rec.cut", cut_path, "--fast"},
      &out, &err, 60s);
  INFO(err);
  CHECK(rc == 3);
  CHECK_THAT(err, Contains("truncated") && Contains("offset " + std::to_string(ends[keep - 1])) &&
                      Contains("replayed the 4 messages before it"));
  size_t got = 0;
  for (int i = 0; i < 10; ++i) got += rg.take(50ms).size() + rh.take(50ms).size() + rw.take(50ms).size();
  CHECK(got == keep);
}

TEST_CASE("a file of random bytes is refused by lfh-replay with a clear error", "[record]") {
  const std::string path = path_of("noise.mcap");
  std::mt19937 rng(11);
  std::ofstream o(path, std::ios::binary);
  for (int i = 0; i < 10000; ++i) o.put(static_cast<char>(rng()));
  o.close();
  std::string out, err;
  const int rc =
      test::run({test::bin("lfh-replay"), "--domain", "25", "--experiment", "rec.noise", path}, &out, &err, 30s);
  CHECK(rc == 1);
  CHECK_THAT(err, Contains("noise.mcap") && Contains("not an MCAP file") && Contains("offset 0"));
}

TEST_CASE("lfh-record closes its file properly on SIGINT and SIGTERM", "[record]") {
  for (int sig : {SIGINT, SIGTERM}) {
    const uint32_t domain = 26;
    const std::string path = path_of("signal.mcap");
    test::Process rec(record_cmd(domain, "rec.sig", path, ""));
    {
      Domain d(test::on_domain(domain));
      Participant p(d, "rec.sig");
      Writer<TrajectoryGroup> w(p);
      REQUIRE(w.wait_for_readers(1, 20s));
      for (uint64_t i = 0; i < 3; ++i) w.write(test::make_group(i));
      dds_wait_for_acks(w.handle(), DDS_SECS(10));
    }
    std::this_thread::sleep_for(200ms);
    rec.signal(sig);
    INFO("signal " << sig);
    REQUIRE(rec.wait(20s) == 0);
    mcap::Reader r(path);
    mcap::Message m;
    size_t n = 0;
    while (r.next(m)) ++n;
    CHECK(n == 3);
    CHECK(r.complete());
    CHECK_FALSE(r.problem());
  }
}

TEST_CASE("the standard MCAP reader (@mcap/core) reads lfh-record's files", "[record][interop]") {
  const Fixture& f = recorded();
  const std::string script = std::string(LFH_SOURCE_DIR) + "/tests/npm/read_mcap.mjs";
  const std::string modules = std::string(LFH_SOURCE_DIR) + "/tests/npm/node_modules/@mcap/core";
  INFO("run launch_scripts/install_deps.sh to install the pinned npm packages");
  REQUIRE(std::filesystem::exists(modules));
  std::string out, err;
  const int rc = test::run({"/usr/bin/env", "node", script, f.path}, &out, &err, 60s);
  INFO(err);
  REQUIRE(rc == 0);
  const auto j = nlohmann::json::parse(out);

  mcap::Reader r(f.path);
  std::map<uint16_t, size_t> counts;
  std::vector<size_t> sizes;
  mcap::Message m;
  while (r.next(m)) {
    ++counts[m.channel_id];
    sizes.push_back(m.data.size());
  }
  CHECK(j["schemas"].size() == r.schemas().size());
  CHECK(j["channels"].size() == r.channels().size());
  CHECK(j["statistics"]["messageCount"] == f.published.total());
  CHECK(j["indexedTotal"] == f.published.total());
  CHECK(j["streamTotal"] == f.published.total());
  for (const auto& [ch, n] : counts) {
    CHECK(j["indexedCounts"][std::to_string(ch)] == n);
    CHECK(j["streamCounts"][std::to_string(ch)] == n);
  }
  CHECK(j["payloadSizes"].get<std::vector<size_t>>() == sizes);
  for (const auto& c : j["channels"]) {
    CHECK(c["messageEncoding"] == "cdr");
    CHECK(topic_from_name(c["topic"].get<std::string>()).has_value());
  }
  for (const auto& s : j["schemas"]) CHECK(s["encoding"] == "omgidl");
}

TEST_CASE("lfh-status shows the heartbeat of a running process, and nothing for an empty experiment", "[status]") {
  const uint32_t domain = 27;
  test::Process rec(record_cmd(domain, "stat", path_of("status.mcap"), ""));
  std::string out, err;
  int rc =
      test::run({test::bin("lfh-status"), "--domain", std::to_string(domain), "--experiment", "stat", "--wait", "3"},
                &out, &err, 30s);
  INFO(out << err);
  CHECK(rc == 0);
  CHECK_THAT(out, Contains("record") && Contains("running") && Contains(std::to_string(rec.pid())));
  rec.signal(SIGINT);
  CHECK(rec.wait(20s) == 0);
  rc = test::run({test::bin("lfh-status"), "--domain", std::to_string(domain), "--experiment", "nobody", "--wait", "1"},
                 &out, &err, 30s);
  CHECK(rc == 2);  // no heartbeat at all
}
