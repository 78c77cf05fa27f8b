#include "tests/support/samples.hpp"

#include <random>

namespace lfh::test {
namespace {

std::vector<uint8_t> bytes(std::mt19937_64& rng, size_t n) {
  std::vector<uint8_t> v(n);
  for (auto& b : v) b = static_cast<uint8_t>(rng());
  return v;
}

std::vector<float> floats(std::mt19937_64& rng, size_t n) {
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::vector<float> v(n);
  for (auto& f : v) f = u(rng);
  return v;
}

}  // namespace

TrajectoryGroup make_group(uint64_t seed, int k, int steps, size_t frame_bytes) {
  std::mt19937_64 rng(seed);
  TrajectoryGroup g;
  g.experiment = "test";
  g.group_id = "actor0-" + std::to_string(seed);
  g.kind = GroupKind::Train;
  g.actor_id = "actor0";
  g.policy_version = seed % 7;
  g.task_id = "pick_up_red_cube";
  g.instruction = "pick up the red cube";
  g.scene_objects = {"red cube", "green cube", "bowl"};
  g.fixture_joints = {"drawer"};
  g.initial_state = seed;
  g.created_ns = static_cast<int64_t>(seed * 1000);
  for (int i = 0; i < k; ++i) {
    Trajectory t;
    for (int s = 0; s < steps; ++s) {
      Step st;
      st.frame = {64, 64, 3, ImageEncoding::RawRgb8, bytes(rng, frame_bytes)};
      st.proprio = floats(rng, 4);
      st.action = floats(rng, 4);
      st.logprob = floats(rng, 1)[0];
      st.state.object_pose = floats(rng, 21);
      st.state.fixture_qpos = floats(rng, 1);
      st.state.touching = {0, 1, 0};
      st.human = s % 3 == 2;  // some steps a person drove
      t.steps.push_back(std::move(st));
    }
    t.reward = static_cast<float>(i % 2);
    t.success = i % 2 == 1;
    t.termination = t.success ? "success" : "timeout";
    t.relabel_frames.push_back({128, 128, 3, ImageEncoding::Jpeg, bytes(rng, 500)});
    t.relabel_frame_steps = {0};
    t.final_state.object_pose = std::vector<float>(7 * 3, 0.25f);
    t.final_state.touching = {0, 1, 0};
    g.trajectories.push_back(std::move(t));
  }
  g.incarnation = "0123456789abcdef";
  g.settings = {{"actor.k", std::to_string(k)}, {"policy.image_size", "64"}};
  return g;
}

TrajectoryGroup make_group_of_size(uint64_t seed, size_t n) { return make_group(seed, 1, 1, n); }

HindsightGroup make_hindsight(uint64_t seed) {
  HindsightGroup h;
  h.experiment = "test";
  h.group_id = "actor0-" + std::to_string(seed);
  h.policy_version = seed % 7;
  h.status = HindsightStatus::Relabeled;
  h.mode = RelabelMode::Lfh;
  h.anchor_index = 1;
  h.original_instruction = "pick up the red cube";
  h.instruction = "push the green cube left";
  h.rewards = {1.f, 0.5f, 0.f, 1.f};
  h.reasoning = "the gripper touched the green cube and moved it";
  h.backend = "oracle";
  h.latency_s = 0.25;
  h.queries = 5;
  h.relabeler_id = "relabeler0";
  h.created_ns = static_cast<int64_t>(seed);
  h.group_digest = 0x1234567890abcdefull ^ seed;
  return h;
}

PolicyWeights make_weights(uint64_t version, size_t n) {
  std::mt19937_64 rng(version);
  PolicyWeights w;
  w.experiment = "test";
  w.version = version;
  w.architecture = R"({"type":"cnn-film","frame":[64,64,3]})";
  w.architecture_hash = "abc123";
  w.parameters = bytes(rng, n);
  w.checksum = fnv1a64(w.parameters.data(), w.parameters.size());
  w.learner_id = "learner0";
  w.created_ns = static_cast<int64_t>(version);
  return w;
}

Status make_status(uint64_t seq) {
  Status s;
  s.experiment = "test";
  s.role = "actor";
  s.process_id = "3";
  s.state = ProcessState::Running;
  s.host = "localhost";
  s.pid = 42;
  s.seq = seq;
  s.time_ns = static_cast<int64_t>(seq);
  s.counters = {{"groups", 3.0}, {"steps", 120.0}};
  s.last_error = "";
  s.incarnation = "fedcba9876543210";
  s.started_ns = 1000;
  return s;
}

}  // namespace lfh::test
