#include "common/messages.hpp"

#include "common/error.hpp"

#include <chrono>
#include <cstdio>
#include <random>

namespace lfh {

const char* to_string(GroupKind k) {
  switch (k) {
    case GroupKind::Train:
      return "TRAIN";
    case GroupKind::Eval:
      return "EVAL";
    case GroupKind::Demo:
      return "DEMO";
  }
  return "?";
}

const char* to_string(HindsightStatus s) {
  switch (s) {
    case HindsightStatus::NotSelected:
      return "NOT_SELECTED";
    case HindsightStatus::Relabeled:
      return "RELABELED";
    case HindsightStatus::Nothing:
      return "NOTHING";
    case HindsightStatus::SameInstruction:
      return "SAME_INSTRUCTION";
    case HindsightStatus::BackendFailed:
      return "BACKEND_FAILED";
  }
  return "?";
}

const char* to_string(RelabelMode m) {
  switch (m) {
    case RelabelMode::Lfh:
      return "lfh";
    case RelabelMode::RephraseOnly:
      return "rephrase-only";
    case RelabelMode::RewardOnly:
      return "reward-only";
    case RelabelMode::RandomReward:
      return "random-reward";
  }
  return "?";
}

RelabelMode relabel_mode_from_string(const std::string& s) {
  for (auto m : {RelabelMode::Lfh, RelabelMode::RephraseOnly, RelabelMode::RewardOnly, RelabelMode::RandomReward})
    if (s == to_string(m)) return m;
  throw Error("unknown relabel mode '" + s + "' (lfh, rephrase-only, reward-only, random-reward)");
}

const char* to_string(ProcessState s) {
  switch (s) {
    case ProcessState::Starting:
      return "starting";
    case ProcessState::Waiting:
      return "waiting";
    case ProcessState::Running:
      return "running";
    case ProcessState::Stopping:
      return "stopping";
    case ProcessState::Stopped:
      return "stopped";
    case ProcessState::Failed:
      return "failed";
  }
  return "?";
}

uint64_t fnv1a64(const uint8_t* data, size_t size) {
  uint64_t h = 14695981039346656037ull;  // FNV-1a 64 offset basis
  for (size_t i = 0; i < size; ++i) {
    h ^= data[i];
    h *= 1099511628211ull;
  }
  return h;
}

size_t payload_bytes(const TrajectoryGroup& g) {
  size_t n = 0;
  for (const auto& t : g.trajectories) {
    for (const auto& s : t.steps) {
      n += s.frame.data.size() +
           4 * (s.proprio.size() + s.action.size() + 1 + s.state.object_pose.size() + s.state.fixture_qpos.size()) +
           s.state.touching.size();
    }
    for (const auto& f : t.relabel_frames) n += f.data.size();
  }
  return n;
}

namespace {

// FNV-1a 64 continued over more bytes.
uint64_t fnv_more(uint64_t h, const void* data, size_t size) {
  const auto* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

uint64_t group_digest(const TrajectoryGroup& g) {
  uint64_t h = 14695981039346656037ull;
  // The content, not who made it: a restarted actor that rolls a draw again (deterministic)
  // makes the same group, a second copy of an id other rollouts.
  h = fnv_more(h, g.group_id.data(), g.group_id.size() + 1);  // the NUL parts the fields
  for (const auto& t : g.trajectories) {
    const uint64_t n = t.steps.size();
    h = fnv_more(h, &n, sizeof n);
    for (const auto& s : t.steps) {
      h = fnv_more(h, s.action.data(), s.action.size() * sizeof(float));
      h = fnv_more(h, &s.logprob, sizeof s.logprob);
      const uint8_t human = s.human;
      h = fnv_more(h, &human, 1);
    }
    h = fnv_more(h, &t.reward, sizeof t.reward);
  }
  return h;
}

std::string new_incarnation() {
  std::random_device rd;
  char b[17];
  std::snprintf(b, sizeof b, "%08x%08x", rd(), rd());
  return b;
}

const std::string& process_incarnation() {
  static const std::string id = new_incarnation();
  return id;
}

int64_t process_started_ns() {
  static const int64_t t =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  return t;
}

std::string fnv1a64_hex(const std::string& text) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx",
                static_cast<unsigned long long>(fnv1a64(reinterpret_cast<const uint8_t*>(text.data()), text.size())));
  return buf;
}

}  // namespace lfh
