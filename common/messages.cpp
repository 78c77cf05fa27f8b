#include "common/messages.hpp"

#include "common/error.hpp"

#include <cstdio>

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

std::string fnv1a64_hex(const std::string& text) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx",
                static_cast<unsigned long long>(fnv1a64(reinterpret_cast<const uint8_t*>(text.data()), text.size())));
  return buf;
}

}  // namespace lfh
