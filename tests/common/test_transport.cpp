// The DDS transport between separate processes: every topic type (16 MiB included), late joiners
// of PolicyWeights, partition isolation, and samples of another schema version.
#include <catch2/catch.hpp>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <thread>

#include "common/dds.hpp"
#include "common/error.hpp"
#include "common/topics.hpp"
#include "tests/support/process.hpp"
#include "tests/support/samples.hpp"

using namespace lfh;
using namespace std::chrono_literals;

namespace {

template <class Msg>
std::vector<Msg> collect(Reader<Msg>& r, size_t n, std::chrono::milliseconds timeout) {
  std::vector<Msg> got;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (got.size() < n && std::chrono::steady_clock::now() < deadline)
    for (auto& m : r.take(50ms, 16)) got.push_back(std::move(m));
  return got;
}

bool wait_for_output(test::Process& p, const std::string& text, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (p.out().find(text) == std::string::npos) {
    if (std::chrono::steady_clock::now() >= deadline || !p.running()) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

}  // namespace

TEST_CASE("every topic type round-trips through a second process, a 16 MiB group included", "[transport]") {
  const uint32_t domain = 11;
  test::Process peer({test::bin("lfh-test-peer"), "--domain", std::to_string(domain), "echo", "--in", "rt.in", "--out",
                      "rt.out", "--count", "5"});
  Domain d(test::on_domain(domain));
  Participant pin(d, "rt.in"), pout(d, "rt.out");
  Writer<TrajectoryGroup> wg(pin);
  Writer<HindsightGroup> wh(pin);
  Writer<PolicyWeights> ww(pin);
  Writer<Status> ws(pin);
  Reader<TrajectoryGroup> rg(pout);
  Reader<HindsightGroup> rh(pout);
  Reader<PolicyWeights> rw(pout);
  Reader<Status> rs(pout);
  REQUIRE(wg.wait_for_readers(1, 20s));
  REQUIRE(wh.wait_for_readers(1, 20s));
  REQUIRE(ww.wait_for_readers(1, 20s));
  REQUIRE(ws.wait_for_readers(1, 20s));
  REQUIRE(rg.wait_for_writers(1, 20s));
  REQUIRE(rs.wait_for_writers(1, 20s));

  const auto small = test::make_group(1, 8, 5);
  const auto big = test::make_group_of_size(2, (16u << 20) + 12345);
  const auto hind = test::make_hindsight(3);
  const auto weights = test::make_weights(4, 3 << 20);
  const auto status = test::make_status(5);
  wg.write(small);
  wg.write(big);
  wh.write(hind);
  ww.write(weights);
  ws.write(status);

  auto groups = collect(rg, 2, 30s);
  auto hinds = collect(rh, 1, 10s);
  auto ws_got = collect(rw, 1, 10s);
  auto ss = collect(rs, 1, 10s);
  REQUIRE(groups.size() == 2);
  CHECK(groups[0] == small);
  CHECK(groups[1].trajectories[0].steps[0].frame.data.size() == (16u << 20) + 12345);
  CHECK(groups[1] == big);
  REQUIRE(hinds.size() == 1);
  CHECK(hinds[0] == hind);
  REQUIRE(ws_got.size() == 1);
  CHECK(ws_got[0] == weights);
  CHECK(fnv1a64(ws_got[0].parameters.data(), ws_got[0].parameters.size()) == ws_got[0].checksum);
  REQUIRE(ss.size() == 1);
  CHECK(ss[0] == status);
  CHECK(peer.wait(30s) == 0);
}

TEST_CASE("a late-joining PolicyWeights reader gets the newest version and only that", "[transport]") {
  const uint32_t domain = 12;
  test::Process peer({test::bin("lfh-test-peer"), "--domain", std::to_string(domain), "weights", "--experiment", "late",
                      "--versions", "5", "--hold-ms", "15000"});
  REQUIRE(wait_for_output(peer, "published 5", 20s));
  Domain d(test::on_domain(domain));
  Participant p(d, "late");
  Reader<PolicyWeights> r(p);
  auto got = collect(r, 1, 15s);
  // Anything more would arrive right behind the first; listen a little longer.
  for (auto& m : r.take(1500ms, 16)) got.push_back(std::move(m));
  REQUIRE(got.size() == 1);
  CHECK(got[0].version == 5);
  CHECK(got[0] == test::make_weights(5));
}

TEST_CASE("a stray writer's weights do not push the learner's out of a late joiner's reader", "[transport]") {
  // Both transient-local on the one PolicyWeights instance, the stray's written last: a reader
  // of depth 1 would hand a late-joining actor only the stray's, which it refuses, and the
  // actor would wait for weights forever (seen in test_e2e under load).
  const uint32_t domain = 18;
  Domain d(test::on_domain(domain));
  Participant learner(d, "stray"), stray(d, "stray"), actor(d, "stray");
  Writer<PolicyWeights> ours(learner), theirs(stray);
  PolicyWeights mine = test::make_weights(3), other = test::make_weights(99);
  mine.experiment = "stray";
  other.experiment = "another";
  ours.write(mine);
  theirs.write(other);
  Reader<PolicyWeights> r(actor);
  auto got = collect(r, 2, 10s);
  for (auto& m : r.take(500ms, 16)) got.push_back(std::move(m));
  REQUIRE(got.size() == 2);
  CHECK(std::count_if(got.begin(), got.end(), [](const PolicyWeights& w) { return w.experiment == "stray"; }) == 1);
}

TEST_CASE("two experiments on one domain do not see each other's samples", "[transport]") {
  const uint32_t domain = 13;
  Domain d(test::on_domain(domain));
  Participant pa(d, "iso.a"), pb(d, "iso.b");
  Reader<TrajectoryGroup> ra(pa), rb(pb);
  test::Process peer_a({test::bin("lfh-test-peer"), "--domain", std::to_string(domain), "groups", "--experiment",
                        "iso.a", "--count", "3", "--seed", "100"});
  test::Process peer_b({test::bin("lfh-test-peer"), "--domain", std::to_string(domain), "groups", "--experiment",
                        "iso.b", "--count", "4", "--seed", "200"});
  REQUIRE(peer_a.wait(40s) == 0);
  REQUIRE(peer_b.wait(40s) == 0);
  auto a = collect(ra, 3, 10s);
  auto b = collect(rb, 4, 10s);
  for (auto& m : ra.take(500ms, 16)) a.push_back(m);
  for (auto& m : rb.take(500ms, 16)) b.push_back(m);
  REQUIRE(a.size() == 3);
  REQUIRE(b.size() == 4);
  for (const auto& g : a) {
    CHECK(g.experiment == "iso.a");
    CHECK((g.initial_state >= 100 && g.initial_state < 103));
  }
  for (const auto& g : b) {
    CHECK(g.experiment == "iso.b");
    CHECK((g.initial_state >= 200 && g.initial_state < 204));
  }
}

TEST_CASE("a sample of another schema version is skipped with one clear error", "[transport]") {
  const uint32_t domain = 14;
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(64);
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("test", sink));

  Domain d(test::on_domain(domain));
  Participant p(d, "schema");
  Reader<TrajectoryGroup> r(p);
  test::Process peer({test::bin("lfh-test-peer"), "--domain", std::to_string(domain), "groups", "--experiment",
                      "schema", "--count", "6", "--seed", "10", "--bad-schema"});
  REQUIRE(peer.wait(40s) == 0);
  auto got = collect(r, 3, 10s);
  for (auto& m : r.take(500ms, 16)) got.push_back(m);
  spdlog::set_default_logger(previous);

  REQUIRE(got.size() == 3);  // groups 1, 3, 5 carry the right version
  for (const auto& g : got) CHECK(g.initial_state % 2 == 1);
  CHECK(r.schema_mismatches() == 3);
  const auto lines = sink->last_formatted();
  size_t errors = 0;
  for (const auto& l : lines)
    if (l.find("schema version " + std::to_string(kSchemaVersion + 1)) != std::string::npos &&
        l.find("lfh/TrajectoryGroup") != std::string::npos)
      ++errors;
  CHECK(errors == 1);  // once per writer, not once per sample
}

TEST_CASE("a write nobody takes times out with an error that says so", "[transport]") {
  const uint32_t domain = 15;
  Domain d(test::on_domain(domain));
  Participant p(d, "block");
  Qos rq = qos::stream_reader();
  dds_qset_resource_limits(rq.get(), 1, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  Reader<TrajectoryGroup> r(p, rq);
  Qos wq = qos::stream_writer();
  dds_qset_reliability(wq.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(200));
  dds_qset_resource_limits(wq.get(), 1, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  Writer<TrajectoryGroup> w(p, wq);
  REQUIRE(w.wait_for_readers(1, 5s));
  bool timed_out = false;
  for (int i = 0; i < 10 && !timed_out; ++i) {
    try {
      w.write(test::make_group(static_cast<uint64_t>(i)));
    } catch (const DdsError& e) {
      timed_out = true;
      CHECK(e.code() == DDS_RETCODE_TIMEOUT);
      CHECK_THAT(e.what(), Catch::Contains("lfh/TrajectoryGroup") && Catch::Contains("max_blocking_time"));
    }
  }
  CHECK(timed_out);
}
