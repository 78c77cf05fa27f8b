// The LfH relabeling rules on hand-built sim groups: selection thresholds, the anchor, NOTHING,
// the same-instruction skip, the shared g', the 0.5 mapping, the ablation modes, and the
// service's queue (overflow and shutdown answer every group exactly once).
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <set>
#include <thread>

#include "relabeler/evaluate.hpp"
#include "relabeler/oracle.hpp"
#include "relabeler/rules.hpp"
#include "relabeler/service.hpp"
#include "tasks/predicates.hpp"

using namespace lfh;
using namespace lfh::relabeler;

namespace {

const std::vector<std::string> kObjects = {"red cube", "green cube", "plate"};

// Object positions (x, y, z) -> PrivilegedState.
PrivilegedState state(std::vector<std::array<float, 3>> pos, std::vector<uint8_t> touching) {
  PrivilegedState s;
  for (const auto& p : pos) s.object_pose.insert(s.object_pose.end(), {p[0], p[1], p[2], 1, 0, 0, 0});
  s.touching = std::move(touching);
  return s;
}

const std::vector<std::array<float, 3>> kStart = {{0, 0, 0.02f}, {0, 0.14f, 0.02f}, {0.17f, 0.2f, 0.005f}};

// What a trajectory did: "idle" (no contact), "lift_red" (red cube 10 cm up, held),
// "push_green" (green cube 8 cm to +y), "touch_red" (touched, nothing moved), "red_on_plate".
Trajectory trajectory(const std::string& what, float reward) {
  Trajectory t;
  auto end = kStart;
  std::vector<uint8_t> touch = {0, 0, 0};
  if (what == "lift_red") {
    end[0][2] = 0.12f;
    touch = {1, 0, 0};
  } else if (what == "lift_red_barely") {
    end[0][2] = 0.02f + 0.0505f;  // just above the 5 cm threshold
    touch = {1, 0, 0};
  } else if (what == "push_green") {
    end[1][1] = 0.22f;
    touch = {0, 1, 0};
  } else if (what == "touch_red") {
    touch = {1, 0, 0};
  } else if (what == "red_on_plate") {
    end[0] = {0.17f, 0.2f, 0.03f};
    touch = {1, 0, 0};
  }
  for (int s = 0; s < 3; ++s) {
    Step st;
    st.state = state(s == 0 ? kStart : end, s == 0 ? std::vector<uint8_t>{0, 0, 0} : touch);
    t.steps.push_back(st);
  }
  t.final_state = state(end, {0, 0, 0});
  t.reward = reward;
  t.success = reward > 0.5f;
  return t;
}

TrajectoryGroup group(const std::string& id, const std::string& instruction, const std::vector<std::string>& what,
                      const std::vector<float>& rewards) {
  TrajectoryGroup g;
  g.experiment = "test";
  g.group_id = id;
  g.instruction = instruction;
  g.scene_objects = kObjects;
  for (size_t i = 0; i < what.size(); ++i) g.trajectories.push_back(trajectory(what[i], rewards[i]));
  return g;
}

tasks::Thresholds thresholds() { return tasks::load_thresholds(std::string(LFH_TASKS_DIR) + "/predicates.yaml"); }

// A scripted backend: counts calls, answers what it is told.
struct ScriptedBackend : Backend {
  Proposal next;
  std::atomic<int> proposes{0}, scores{0};
  std::chrono::milliseconds delay{0};
  std::string name() const override { return "scripted"; }
  Proposal propose(const TrajectoryGroup&, int) override {
    ++proposes;
    std::this_thread::sleep_for(delay);
    return next;
  }
  Scores score(const TrajectoryGroup& g, const std::string&) override {
    ++scores;
    Scores s;
    s.rewards.assign(g.trajectories.size(), 1.f);
    s.rewards[0] = 0.f;
    return s;
  }
  Proposal rephrase(const TrajectoryGroup&) override { return next; }
};

}  // namespace

TEST_CASE("selection by threshold, all, and random fraction", "[relabeler]") {
  const auto g = group("sel", "pick up the red cube", {"idle", "idle", "lift_red", "idle"}, {0, 0, 1, 0});  // mean 0.25
  Rules r;
  r.eta = 0.1;
  CHECK_FALSE(selected(g, r));
  r.eta = 0.5;
  CHECK(selected(g, r));
  r.eta = 0.8;
  CHECK(selected(g, r));
  const auto all_ok = group("ok", "pick up the red cube", {"lift_red", "lift_red"}, {1, 1});
  CHECK_FALSE(selected(all_ok, r));
  r.selection = "all";
  CHECK(selected(all_ok, r));
  r.selection = "random";
  r.fraction = 0.3;
  int taken = 0;
  for (int i = 0; i < 1000; ++i)
    taken += selected(group("r" + std::to_string(i), "pick up the red cube", {"idle"}, {0}), r);
  CHECK(taken > 240);
  CHECK(taken < 360);
}

TEST_CASE("the anchor is uniform among failures and fixed by seed and group id", "[relabeler]") {
  std::map<int, int> seen;
  for (int i = 0; i < 600; ++i) {
    const auto g =
        group("a" + std::to_string(i), "pick up the red cube", {"idle", "lift_red", "idle", "idle"}, {0, 1, 0, 0});
    const int a = choose_anchor(g, 7);
    CHECK(a != 1);
    CHECK(choose_anchor(g, 7) == a);
    ++seen[a];
  }
  CHECK(seen.size() == 3);
  for (const auto& [k, n] : seen) CHECK(n > 150);
  CHECK(choose_anchor(group("none", "pick up the red cube", {"lift_red"}, {1}), 7) == -1);
}

TEST_CASE("the oracle names the anchor's most salient achievement and scores the group under it", "[relabeler]") {
  OracleBackend oracle(thresholds(), {}, 1);
  Rules r;
  // Anchor: trajectory 1 or 3 (the failures); both lifted the red cube.
  const auto g = group("o1", "push the green cube left", {"push_green", "lift_red", "idle", "lift_red"}, {1, 0, 0, 0});
  const HindsightGroup h = relabel(g, oracle, r, "relabeler0");
  REQUIRE(h.status == HindsightStatus::Relabeled);
  CHECK((h.anchor_index == 1 || h.anchor_index == 2 || h.anchor_index == 3));
  if (h.anchor_index != 2) {
    CHECK(h.instruction == "pick up the red cube");
    CHECK(h.rewards == std::vector<float>{0, 1, 0, 1});  // one g' for all K, judged on each
  }
  CHECK(h.original_instruction == "push the green cube left");
  CHECK(h.mode == RelabelMode::Lfh);
  CHECK(h.backend == "oracle");

  // On the plate beats lifted; a trajectory that only touched gets NOTHING.
  const auto g2 = group("o2", "pick up the green cube", {"red_on_plate"}, {0});
  CHECK(relabel(g2, oracle, r, "r").instruction == "put the red cube on the plate");
  const auto g3 = group("o3", "pick up the green cube", {"touch_red", "idle"}, {0, 0});
  for (int i = 0; i < 2; ++i) {
    const auto h3 = relabel(group("o3" + std::to_string(i), "pick up the green cube", {"touch_red", "idle"}, {0, 0}),
                            oracle, r, "r");
    CHECK(h3.status == HindsightStatus::Nothing);
    CHECK(h3.rewards.empty());
  }
  (void)g3;
}

TEST_CASE("the unsure band maps near-threshold outcomes to 0.5", "[relabeler]") {
  OracleConfig c;
  c.unsure_band = 0.002;
  OracleBackend oracle(thresholds(), c, 1);
  const auto g = group("u", "push the green cube left", {"lift_red", "lift_red_barely", "idle"}, {0, 0, 0});
  const Scores s = oracle.score(g, "pick up the red cube");
  CHECK(s.rewards == std::vector<float>{1, 0.5f, 0});
}

TEST_CASE("the VLM-like judge errs near a threshold, not far from it, and abstains there with unsure", "[relabeler]") {
  CHECK(judge_error(0, 0.005) == 0.5);
  CHECK(judge_error(-0.005, 0.005) == Catch::Detail::Approx(0.5 * std::exp(-1.0)));
  CHECK(judge_error(0.002, 0.005) > judge_error(0.004, 0.005));
  CHECK(judge_error(0.0, 0.0) == 0.0);  // off
  OracleConfig c;
  c.error_scale = 0.005;
  PromptParts no_unsure;
  no_unsure.unsure = false;
  OracleBackend judge(thresholds(), c, 1, no_unsure);
  // Lifted 0.5 mm past its threshold (wrong 45 % of the time), 5 cm past (never, in practice),
  // and an untouched cube 5 cm short of it.
  const auto g = [](int i) {
    return group("j" + std::to_string(i), "pick up the green cube", {"lift_red_barely", "lift_red", "idle"}, {0, 0, 0});
  };
  int near_wrong = 0, far_wrong = 0;
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    const Scores s = judge.score(g(i), "pick up the red cube");
    near_wrong += s.rewards[0] == 0.f;
    far_wrong += (s.rewards[1] == 0.f) + (s.rewards[2] == 1.f);
  }
  CHECK(near_wrong > n * 0.35);  // expected 0.45 n
  CHECK(near_wrong < n * 0.55);
  CHECK(far_wrong == 0);
  CHECK(judge.score(g(7), "pick up the red cube").rewards == judge.score(g(7), "pick up the red cube").rewards);
  c.unsure_band = 0.002;  // with unsure, the judge abstains where it would be unreliable
  OracleBackend abstaining(thresholds(), c, 1);
  for (int i = 0; i < 50; ++i) CHECK(abstaining.score(g(i), "pick up the red cube").rewards[0] == 0.5f);
}

TEST_CASE("prompt ablations on the oracle: no Nothing option guesses a goal, no unsure scores 1 or 0", "[relabeler]") {
  OracleConfig c;
  c.unsure_band = 0.002;
  PromptParts parts;
  parts.nothing = false;
  parts.unsure = false;
  OracleBackend ablated(thresholds(), c, 1, parts);
  OracleBackend full(thresholds(), c, 1);
  const auto idle = group("n1", "pick up the green cube", {"idle", "idle"}, {0, 0});
  CHECK(full.propose(idle, 0).kind == Proposal::Kind::Nothing);
  const Proposal guessed = ablated.propose(idle, 0);
  REQUIRE(guessed.kind == Proposal::Kind::Instruction);
  CHECK_NOTHROW(tasks::parse(guessed.instruction, {kObjects, {}}));    // a goal of the scene's grammar
  CHECK(guessed.instruction == ablated.propose(idle, 0).instruction);  // seeded by the group
  const auto touched = group("n2", "pick up the green cube", {"touch_red"}, {0});
  CHECK(full.propose(touched, 0).kind == Proposal::Kind::Nothing);
  CHECK(ablated.propose(touched, 0).kind == Proposal::Kind::Instruction);
  const auto g = group("u", "push the green cube left", {"lift_red", "lift_red_barely", "idle"}, {0, 0, 0});
  CHECK(ablated.score(g, "pick up the red cube").rewards == std::vector<float>{1, 1, 0});  // 0.5 with the band
}

TEST_CASE("same-instruction skip spends no reward queries; backend failures are answered", "[relabeler]") {
  ScriptedBackend b;
  Rules r;
  const auto g = group("s", "pick up the red cube", {"idle", "idle"}, {0, 0});
  b.next.kind = Proposal::Kind::Instruction;
  b.next.instruction = "Pick up the RED cube.";
  const auto h = relabel(g, b, r, "r");
  CHECK(h.status == HindsightStatus::SameInstruction);
  CHECK(b.scores == 0);
  CHECK(h.rewards.empty());
  b.next.instruction = "pick up the green cube";
  CHECK(relabel(g, b, r, "r").status == HindsightStatus::Relabeled);
  CHECK(b.scores == 1);
  b.next.kind = Proposal::Kind::Failed;
  b.next.error = "no <final> tag in: blah";
  const auto f = relabel(g, b, r, "r");
  CHECK(f.status == HindsightStatus::BackendFailed);
  CHECK(f.error == "no <final> tag in: blah");
  const auto ok = group("n", "pick up the red cube", {"lift_red"}, {1});
  CHECK(relabel(ok, b, r, "r").status == HindsightStatus::NotSelected);
}

TEST_CASE("a proposal the task grammar cannot parse is a failed answer, and costs no reward query", "[relabeler]") {
  ScriptedBackend b;
  Rules r;
  auto g = group("s", "pick up the red cube", {"idle", "idle"}, {0, 0});
  g.fixture_joints = {"drawer"};  // a fixture of the scene, which no one picks up
  b.next.kind = Proposal::Kind::Instruction;
  for (const char* bad :
       {"the red the cube push", "pick up the drawer", "push the red cube sideways", "pick up the teapot"}) {
    INFO(bad);
    b.next.instruction = bad;
    const int scores_before = b.scores;
    const auto h = relabel(g, b, r, "r");
    CHECK(h.status == HindsightStatus::BackendFailed);
    CHECK_THAT(h.error, Catch::Contains("is not an instruction of the task grammar for this scene"));
    CHECK(b.scores == scores_before);
    // The same rule as evaluate's: no grammar error means parseable, and the other way round.
    CHECK(grammar_error(g, bad).has_value());
  }
  CHECK_FALSE(grammar_error(g, "push the green cube left").has_value());
}

TEST_CASE("ablation modes: rephrase-only, reward-only, random-reward", "[relabeler]") {
  OracleBackend oracle(thresholds(), {}, 1);
  const auto g = group("m", "pick up the red cube", {"lift_red", "idle", "idle", "lift_red_barely"}, {0, 0, 0, 0});
  Rules r;
  r.mode = RelabelMode::RephraseOnly;
  auto h = relabel(g, oracle, r, "r");
  CHECK(h.status == HindsightStatus::Relabeled);
  CHECK(h.instruction == "lift the red cube");
  CHECK(h.rewards == std::vector<float>{0, 0, 0, 0});  // the env's rewards
  r.mode = RelabelMode::RewardOnly;
  h = relabel(g, oracle, r, "r");
  CHECK(h.instruction == g.instruction);
  CHECK(h.rewards == std::vector<float>{1, 0, 0, 1});  // the backend's rewards under g
  r.mode = RelabelMode::RandomReward;
  h = relabel(g, oracle, r, "r");
  CHECK(h.instruction == g.instruction);
  REQUIRE(h.rewards.size() == 4);
  for (float x : h.rewards) CHECK((x == 0.f || x == 0.5f || x == 1.f));
  CHECK(relabel(g, oracle, r, "r").rewards == h.rewards);  // seeded by group id
}

TEST_CASE("the service answers every group once, also on queue overflow and shutdown", "[relabeler][service]") {
  ScriptedBackend b;
  b.next.kind = Proposal::Kind::Instruction;
  b.next.instruction = "pick up the green cube";
  b.delay = std::chrono::milliseconds(50);
  std::mutex mu;
  std::map<std::string, std::vector<HindsightStatus>> answers;
  {
    Service s(b, Rules{}, 2, 3, "r", [&](const HindsightGroup& h, const TrajectoryGroup&) {
      std::lock_guard lk(mu);
      answers[h.group_id].push_back(h.status);
    });
    for (int i = 0; i < 10; ++i)
      s.submit(group("q" + std::to_string(i), "pick up the red cube", {"idle", "idle"}, {0, 0}));
    // 2 in flight at most, 3 waiting: at least 5 of the 10 were dropped from the full queue.
    // Stop once a worker is inside the backend (a fixed sleep lost that race on a loaded machine,
    // and then nothing was relabeled).
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (b.proposes == 0 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    REQUIRE(b.proposes > 0);
    s.stop();
    const auto st = s.stats();
    CHECK(st.submitted == 10);
    CHECK(st.answered == 10);
    CHECK(st.dropped >= 5);
  }
  REQUIRE(answers.size() == 10);
  int relabeled = 0;
  for (const auto& [id, v] : answers) {
    CHECK(v.size() == 1);
    relabeled += v[0] == HindsightStatus::Relabeled;
  }
  CHECK(relabeled >= 1);
  CHECK(relabeled <= 4);
}

TEST_CASE("the service's latency percentiles cover a bounded window of the latest answers", "[relabeler][service]") {
  ScriptedBackend b;
  b.next.kind = Proposal::Kind::Instruction;
  b.next.instruction = "pick up the green cube";
  Service s(
      b, Rules{}, 2, 100, "r", [](const HindsightGroup&, const TrajectoryGroup&) {}, 8);
  for (int i = 0; i < 5; ++i)
    s.submit(group("w" + std::to_string(i), "pick up the red cube", {"idle", "idle"}, {0, 0}));
  s.drain();
  CHECK(s.stats().latency_samples == 5);
  b.delay = std::chrono::milliseconds(30);  // the next answers are slower: the window follows them
  for (int i = 5; i < 25; ++i)
    s.submit(group("w" + std::to_string(i), "pick up the red cube", {"idle", "idle"}, {0, 0}));
  s.drain();
  const auto st = s.stats();
  CHECK(st.answered == 25);
  CHECK(st.latency_samples == 8);  // not 25: the record stays bounded on a long run
  CHECK(st.latency_p50 >= 0.025);  // only the slow, recent answers are in it
}

TEST_CASE("evaluate: the noiseless oracle agrees with the truth, a noisy one does not", "[relabeler][evaluate]") {
  std::vector<TrajectoryGroup> groups;
  for (int i = 0; i < 40; ++i)
    groups.push_back(group("e" + std::to_string(i), "push the green cube left",
                           {i % 4 == 0 ? "idle" : "lift_red", "push_green", "touch_red", "lift_red"}, {0, 1, 0, 0}));
  OracleBackend truth(thresholds(), {}, 3);
  OracleBackend same(thresholds(), {}, 3);
  const EvalReport clean = evaluate(groups, same, truth, 3);
  CHECK(clean.groups == 40);
  CHECK(clean.nothing_fp == 0);
  CHECK(clean.nothing_fn == 0);
  CHECK(clean.valid_instructions == clean.instructions);
  CHECK(clean.true_instructions == clean.valid_instructions);
  CHECK(clean.confusion[0][1] == 0);  // never "no" where the truth is yes
  CHECK(clean.confusion[2][0] == 0);
  OracleConfig noisy;
  noisy.wrong_rate = 0.5;
  noisy.flip_rate = 0.3;
  OracleBackend bad(thresholds(), noisy, 3);
  const EvalReport r = evaluate(groups, bad, truth, 3);
  CHECK(r.true_instructions < r.valid_instructions);
  CHECK(r.confusion[0][1] + r.confusion[2][0] > 0);
  const auto j = to_json(r);
  CHECK(j["reward_agreement"].get<double>() < 1.0);
  CHECK_THAT(to_text(clean), Catch::Contains("agreement 1.000"));
}

TEST_CASE("the oracle names a drawer the arm opened, and not one that was open from the start", "[relabeler]") {
  // Two trajectories on a scene with a drawer; no object contact in either (the flags cover
  // objects only).
  const auto with_drawer = [](float start, float end) {
    TrajectoryGroup g;
    g.group_id = "drawer" + std::to_string(start);
    g.instruction = "pick up the red cube";
    g.scene_objects = kObjects;
    g.fixture_joints = {"drawer"};
    for (int i = 0; i < 2; ++i) {
      Trajectory t;
      Step st;
      st.state = state(kStart, {0, 0, 0});
      st.state.fixture_qpos = {start};
      t.steps.push_back(st);
      t.final_state = state(kStart, {0, 0, 0});
      t.final_state.fixture_qpos = {i == 0 ? end : start};  // only the first one moved it
      g.trajectories.push_back(t);
    }
    return g;
  };
  OracleBackend oracle(thresholds(), {}, 1);
  const Proposal opened = oracle.propose(with_drawer(0.f, 0.12f), 0);
  REQUIRE(opened.kind == Proposal::Kind::Instruction);
  CHECK(opened.instruction == "open the drawer");
  const Scores s = oracle.score(with_drawer(0.f, 0.12f), "open the drawer");
  CHECK(s.rewards == std::vector<float>{1.f, 0.f});
  // Left open from the start: the first trajectory closed it (end 0.0), the second did nothing.
  const Proposal closed = oracle.propose(with_drawer(0.12f, 0.f), 0);
  REQUIRE(closed.kind == Proposal::Kind::Instruction);
  CHECK(closed.instruction == "close the drawer");
  CHECK(oracle.propose(with_drawer(0.12f, 0.f), 1).kind == Proposal::Kind::Nothing);
}
