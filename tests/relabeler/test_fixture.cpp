// The relabeling rules on recorded groups: tests/data/heldout_noisy_demos.mcap was made by the
// project's own tools (see tests/data/README.md): scripted experts with noise on the held-out
// suite, so its groups mix successes and failures, contacts and none. In-process first (every
// rule against the recording), then through lfh-relabeler over DDS (one answer per group, the
// same answers as in-process: choices hang on seed and group id, not on arrival).
#include <catch2/catch.hpp>

#include <csignal>
#include <fstream>
#include <map>

#include "common/dds.hpp"
#include "common/read_recording.hpp"
#include "common/topics.hpp"
#include "relabeler/oracle.hpp"
#include "relabeler/rules.hpp"
#include "tasks/grammar.hpp"
#include "tests/support/process.hpp"

using namespace lfh;
using namespace lfh::relabeler;
using namespace std::chrono_literals;

namespace {

std::vector<TrajectoryGroup> fixture() {
  Recorded r = read_recording(std::string(LFH_SOURCE_DIR) + "/tests/data/heldout_noisy_demos.mcap");
  REQUIRE_FALSE(r.problem);
  REQUIRE(r.groups.size() >= 4);
  return r.groups;
}

double mean_reward(const TrajectoryGroup& g) {
  double m = 0;
  for (const auto& t : g.trajectories) m += t.reward / g.trajectories.size();
  return m;
}

tasks::Thresholds thresholds() { return tasks::load_thresholds(std::string(LFH_TASKS_DIR) + "/predicates.yaml"); }

}  // namespace

TEST_CASE("the rules on recorded groups", "[relabeler][fixture]") {
  const auto groups = fixture();
  OracleBackend oracle(thresholds(), {}, 5);
  std::map<HindsightStatus, int> seen;
  for (double eta : {0.1, 0.5, 0.8}) {
    Rules r;
    r.eta = eta;
    r.seed = 5;
    for (const auto& g : groups) {
      INFO(g.group_id << " '" << g.instruction << "' mean " << mean_reward(g) << " eta " << eta);
      const HindsightGroup h = relabel(g, oracle, r, "test");
      CHECK((h.status != HindsightStatus::NotSelected) == (mean_reward(g) < eta));
      if (h.status == HindsightStatus::NotSelected) continue;
      ++seen[h.status];
      REQUIRE(h.anchor_index >= 0);
      CHECK(g.trajectories[h.anchor_index].reward == 0.f);  // the anchor is a failure
      if (h.status == HindsightStatus::Relabeled) {
        REQUIRE(h.rewards.size() == g.trajectories.size());  // one g' scored on all K
        CHECK(oracle.score(g, h.instruction).rewards == h.rewards);
        CHECK_NOTHROW(tasks::parse(h.instruction, {g.scene_objects, g.fixture_joints}));
        CHECK(tasks::normalize(h.instruction) != tasks::normalize(g.instruction));
        for (float x : h.rewards) CHECK((x == 0.f || x == 0.5f || x == 1.f));
      } else {
        CHECK(h.rewards.empty());
      }
    }
  }
  CHECK(seen[HindsightStatus::Relabeled] > 0);
  CHECK(seen[HindsightStatus::Nothing] + seen[HindsightStatus::SameInstruction] + seen[HindsightStatus::Relabeled] > 0);
}

TEST_CASE("lfh-relabeler answers each replayed group once, as the rules do in-process", "[relabeler][fixture]") {
  auto groups = fixture();
  const uint32_t domain = 52;
  const std::string cfg = test::scratch_dir() + "/relabel.yaml";
  std::ofstream(cfg) << "experiment: fx\ntransport: {domain_id: 52}\nrelabeler: {seed: 5, eta: 0.8, concurrency: 2}\n";
  test::Process relabeler({test::bin("lfh-relabeler"), "--config", cfg});
  Domain d(test::on_domain(domain));
  Participant p(d, "fx");
  Writer<TrajectoryGroup> w(p);
  Reader<HindsightGroup> r(p);
  REQUIRE(w.wait_for_readers(1, 30s));
  REQUIRE(r.wait_for_writers(1, 30s));
  for (auto& g : groups) {
    g.kind = GroupKind::Train;  // the recording holds DEMO groups; the relabeler takes TRAIN ones
    g.experiment = "fx";
    w.write(g);
  }
  std::map<std::string, std::vector<HindsightGroup>> got;
  for (auto t = std::chrono::steady_clock::now();
       got.size() < groups.size() && std::chrono::steady_clock::now() - t < 60s;)
    for (auto& h : r.take(200ms)) got[h.group_id].push_back(h);
  for (auto& h : r.take(500ms)) got[h.group_id].push_back(h);
  REQUIRE(got.size() == groups.size());
  OracleBackend oracle(thresholds(), {}, 5);
  Rules rules;
  rules.eta = 0.8;
  rules.seed = 5;
  for (const auto& g : groups) {
    REQUIRE(got[g.group_id].size() == 1);
    const HindsightGroup& h = got[g.group_id][0];
    const HindsightGroup expect = relabel(g, oracle, rules, "relabeler0");
    CHECK(h.status == expect.status);
    CHECK(h.anchor_index == expect.anchor_index);
    CHECK(h.instruction == expect.instruction);
    CHECK(h.rewards == expect.rewards);
    CHECK(h.experiment == "fx");
  }
  relabeler.signal(SIGINT);
  CHECK(relabeler.wait(30s) == 0);
}
