// lfh-test-peer: the other process of the transport tests.
//   echo    --in P --out Q --count N : republish every sample read in partition P into Q
//   weights --experiment E --versions N --hold-ms T : publish weight versions 1..N, then hold
//   groups  --experiment E --count N [--seed S] [--bad-schema] : publish N TrajectoryGroups
#include <CLI/CLI.hpp>

#include <cstdio>
#include <thread>

#include "common/dds.hpp"
#include "common/process.hpp"
#include "common/topics.hpp"
#include "tests/support/samples.hpp"

using namespace lfh;
using namespace std::chrono_literals;

namespace {

template <class Msg>
size_t pump(Reader<Msg>& r, Writer<Msg>& w) {
  size_t n = 0;
  for (auto& m : r.take(10ms, 16)) {
    w.write(m);
    ++n;
  }
  return n;
}

int echo(Domain& d, const std::string& in, const std::string& out, size_t count, int timeout_ms) {
  Participant pin(d, in), pout(d, out);
  Reader<TrajectoryGroup> r1(pin);
  Reader<HindsightGroup> r2(pin);
  Reader<PolicyWeights> r3(pin);
  Reader<Status> r4(pin);
  Writer<TrajectoryGroup> w1(pout);
  Writer<HindsightGroup> w2(pout);
  Writer<PolicyWeights> w3(pout);
  Writer<Status> w4(pout);
  std::printf("ready\n");
  std::fflush(stdout);
  size_t n = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (n < count && std::chrono::steady_clock::now() < deadline)
    n += pump(r1, w1) + pump(r2, w2) + pump(r3, w3) + pump(r4, w4);
  for (dds_entity_t w : {w1.handle(), w2.handle(), w3.handle(), w4.handle()}) dds_wait_for_acks(w, DDS_SECS(20));
  std::printf("echoed %zu\n", n);
  return n == count ? 0 : 1;
}

int weights(Domain& d, const std::string& experiment, uint64_t versions, int hold_ms) {
  Participant p(d, experiment);
  Writer<PolicyWeights> w(p);
  for (uint64_t v = 1; v <= versions; ++v) w.write(test::make_weights(v));
  std::printf("published %llu\n", static_cast<unsigned long long>(versions));
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::milliseconds(hold_ms));
  return 0;
}

int groups(Domain& d, const std::string& experiment, size_t count, uint64_t seed, bool bad_schema) {
  Participant p(d, experiment);
  Writer<TrajectoryGroup> w(p);
  if (!w.wait_for_readers(1, 20s)) {
    std::fprintf(stderr, "no reader in %s\n", experiment.c_str());
    return 1;
  }
  for (size_t i = 0; i < count; ++i) {
    TrajectoryGroup g = test::make_group(seed + i);
    g.experiment = experiment;
    if (bad_schema && i % 2 == 0) g.schema_version = kSchemaVersion + 1;
    w.write(g);
  }
  dds_wait_for_acks(w.handle(), DDS_SECS(20));
  std::printf("published %zu\n", count);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lfh-test-peer"};
  app.require_subcommand(1);
  int domain = 0;
  app.add_option("--domain", domain)->required();
  std::string in, out, experiment;
  size_t count = 1;
  int timeout_ms = 30000, hold_ms = 3000;
  uint64_t versions = 1, seed = 1;
  bool bad_schema = false;
  auto* e = app.add_subcommand("echo");
  e->add_option("--in", in)->required();
  e->add_option("--out", out)->required();
  e->add_option("--count", count);
  e->add_option("--timeout-ms", timeout_ms);
  auto* w = app.add_subcommand("weights");
  w->add_option("--experiment", experiment)->required();
  w->add_option("--versions", versions);
  w->add_option("--hold-ms", hold_ms);
  auto* g = app.add_subcommand("groups");
  g->add_option("--experiment", experiment)->required();
  g->add_option("--count", count);
  g->add_option("--seed", seed);
  g->add_flag("--bad-schema", bad_schema, "every other group carries another schema version");
  CLI11_PARSE(app, argc, argv);
  try {
    tune_allocator_for_large_samples();
    TransportConfig t;
    t.domain_id = static_cast<uint32_t>(domain);
    Domain d(t);
    if (e->parsed()) return echo(d, in, out, count, timeout_ms);
    if (w->parsed()) return weights(d, experiment, versions, hold_ms);
    return groups(d, experiment, count, seed, bad_schema);
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "lfh-test-peer: %s\n", ex.what());
    return 2;
  }
}
