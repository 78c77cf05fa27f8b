// The C++ value types of every topic: the only form the rest of lfh sees.
//
// They mirror idl/lfh.idl field for field (see there for the meaning of each field);
// common/messages_dds.cpp converts between them and the idlc-generated C types.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lfh {

inline constexpr uint32_t kSchemaVersion = 3;  // must equal lfh::SCHEMA_VERSION in the IDL

enum class ImageEncoding : int32_t { RawRgb8 = 0, Png = 1, Jpeg = 2 };
enum class GroupKind : int32_t { Train = 0, Eval = 1, Demo = 2 };
enum class HindsightStatus : int32_t {
  NotSelected = 0,
  Relabeled = 1,
  Nothing = 2,
  SameInstruction = 3,
  BackendFailed = 4
};
enum class RelabelMode : int32_t { Lfh = 0, RephraseOnly = 1, RewardOnly = 2, RandomReward = 3 };
enum class ProcessState : int32_t { Starting = 0, Waiting = 1, Running = 2, Stopping = 3, Stopped = 4, Failed = 5 };

const char* to_string(GroupKind k);
const char* to_string(HindsightStatus s);
const char* to_string(RelabelMode m);
const char* to_string(ProcessState s);
// The inverse of to_string(RelabelMode) ("lfh", "rephrase-only", ...); throws lfh::Error naming
// the text otherwise.
RelabelMode relabel_mode_from_string(const std::string& s);

struct Image {
  uint16_t width = 0;
  uint16_t height = 0;
  uint16_t channels = 0;
  ImageEncoding encoding = ImageEncoding::RawRgb8;
  std::vector<uint8_t> data;
  bool operator==(const Image&) const = default;
};

struct PrivilegedState {
  std::vector<float> object_pose;  // 7 per scene object
  std::vector<float> fixture_qpos;
  std::vector<uint8_t> touching;  // 1 per scene object
  bool operator==(const PrivilegedState&) const = default;
};

struct Step {
  Image frame;
  std::vector<float> proprio;
  std::vector<float> action;
  float logprob = 0.f;
  PrivilegedState state;
  bool human = false;  // a person drove it: kept out of the policy's ratio
  bool operator==(const Step&) const = default;
};

struct Trajectory {
  std::vector<Step> steps;
  float reward = 0.f;
  bool success = false;
  std::string termination;
  std::vector<Image> relabel_frames;
  std::vector<uint32_t> relabel_frame_steps;
  PrivilegedState final_state;  // sim: after the last action
  bool operator==(const Trajectory&) const = default;
};

struct Setting {
  std::string key, value;
  bool operator==(const Setting&) const = default;
};

struct TrajectoryGroup {
  uint32_t schema_version = kSchemaVersion;
  std::string experiment;
  std::string group_id;
  GroupKind kind = GroupKind::Train;
  std::string actor_id;
  uint64_t policy_version = 0;
  std::string task_id;
  std::string instruction;
  std::vector<std::string> scene_objects;
  std::vector<std::string> fixture_joints;
  uint64_t initial_state = 0;  // index of the suite's initial state the K rollouts share
  int64_t created_ns = 0;
  std::vector<Trajectory> trajectories;
  std::string incarnation;        // the actor process's random id
  std::vector<Setting> settings;  // what it was rolled under (learner/group_check.hpp)
  bool operator==(const TrajectoryGroup&) const = default;
};

struct HindsightGroup {
  uint32_t schema_version = kSchemaVersion;
  std::string experiment;
  std::string group_id;
  uint64_t policy_version = 0;
  HindsightStatus status = HindsightStatus::NotSelected;
  RelabelMode mode = RelabelMode::Lfh;
  int32_t anchor_index = -1;
  std::string original_instruction;
  std::string instruction;
  std::vector<float> rewards;
  std::string reasoning;
  std::string backend;
  double latency_s = 0.0;
  uint32_t queries = 0;
  std::string relabeler_id;
  std::string error;
  int64_t created_ns = 0;
  uint64_t group_digest = 0;  // group_digest() of the group answered
  bool operator==(const HindsightGroup&) const = default;
};

struct PolicyWeights {
  uint32_t schema_version = kSchemaVersion;
  std::string experiment;
  uint64_t version = 0;
  std::string architecture;
  std::string architecture_hash;
  std::vector<uint8_t> parameters;
  uint64_t checksum = 0;
  std::string learner_id;
  int64_t created_ns = 0;
  bool operator==(const PolicyWeights&) const = default;
};

struct WorkItem {
  std::string actor_id;
  std::vector<uint64_t> draws;
  bool operator==(const WorkItem&) const = default;
};

struct WorkOrder {
  uint32_t schema_version = kSchemaVersion;
  std::string experiment;
  uint64_t step = 0;
  uint64_t min_version = 0;
  std::vector<WorkItem> items;
  std::string learner_id;
  int64_t learner_started_ns = 0;
  int64_t created_ns = 0;
  bool operator==(const WorkOrder&) const = default;
};

struct Counter {
  std::string name;
  double value = 0.0;
  bool operator==(const Counter&) const = default;
};

struct Status {
  uint32_t schema_version = kSchemaVersion;
  std::string experiment;
  std::string role;
  std::string process_id;
  ProcessState state = ProcessState::Starting;
  std::string host;
  int32_t pid = 0;
  uint64_t seq = 0;
  int64_t time_ns = 0;
  std::vector<Counter> counters;
  std::string last_error;
  std::string incarnation;  // the process's random id
  int64_t started_ns = 0;
  bool operator==(const Status&) const = default;
};

// FNV-1a 64 over bytes: the PolicyWeights checksum.
uint64_t fnv1a64(const uint8_t* data, size_t size);
// 16 lower-case hex digits of FNV-1a 64 over a text (architecture, config and request keys).
std::string fnv1a64_hex(const std::string& text);

// What a group's rollouts are, in 64 bits: FNV-1a over its id and each trajectory's length,
// actions, log-probs, human marks and reward (not who made it: the same draw rolled again after
// a restart is the same group). A hindsight answer carries the
// digest of the group it was computed on; the learner trains it only on a group with the same.
uint64_t group_digest(const TrajectoryGroup& g);

// A fresh random process incarnation id (16 hex digits), unique across restarts and hosts.
std::string new_incarnation();
// This process's: drawn once, at its first use (a heartbeat's or a group's), and its start time.
const std::string& process_incarnation();
int64_t process_started_ns();

// Approximate serialized size in bytes (for logs and benchmarks).
size_t payload_bytes(const TrajectoryGroup& g);

}  // namespace lfh
