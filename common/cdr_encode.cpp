#include "common/cdr_encode.hpp"

#include <cstring>
#include <string>

namespace lfh::cdr {
namespace {

// The writing side of cdr_decode's In: primitives aligned to their size (at most 8) from the
// start of the body; strings as length (with the NUL), bytes, NUL; sequences as count, elements.
class Out {
 public:
  Out() { bytes_ = {0x00, 0x01, 0x00, 0x00}; }  // CDR_LE, options filled in by finish()

  template <class T>
  void put(T v) {
    align(sizeof(T) > 8 ? 8 : sizeof(T));
    append(&v, sizeof v);
  }
  void put_bool(bool b) { put<uint8_t>(b ? 1 : 0); }
  void str(const std::string& s) {
    put<uint32_t>(static_cast<uint32_t>(s.size() + 1));
    append(s.c_str(), s.size() + 1);
  }
  template <class T>
  void seq(const std::vector<T>& v) {
    put<uint32_t>(static_cast<uint32_t>(v.size()));
    if (v.empty()) return;
    align(sizeof(T) > 8 ? 8 : sizeof(T));
    append(v.data(), v.size() * sizeof(T));
  }
  void strings(const std::vector<std::string>& v) {
    put<uint32_t>(static_cast<uint32_t>(v.size()));
    for (const auto& s : v) str(s);
  }
  void count(size_t n) { put<uint32_t>(static_cast<uint32_t>(n)); }
  // Pads the body to a multiple of 4 and counts the padding in the options' low bits, as Cyclone does.
  std::vector<uint8_t> finish() {
    const size_t pad = (4 - body() % 4) % 4;
    bytes_.resize(bytes_.size() + pad, 0);
    bytes_[3] = static_cast<uint8_t>(pad);
    return std::move(bytes_);
  }

 private:
  size_t body() const { return bytes_.size() - 4; }
  void align(size_t a) { bytes_.resize(bytes_.size() + (a - body() % a) % a, 0); }
  void append(const void* p, size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    bytes_.insert(bytes_.end(), b, b + n);
  }
  std::vector<uint8_t> bytes_;
};

void write(Out& o, const Image& m) {
  o.put(m.width);
  o.put(m.height);
  o.put(m.channels);
  o.put(static_cast<int32_t>(m.encoding));
  o.seq(m.data);
}

void write(Out& o, const PrivilegedState& s) {
  o.seq(s.object_pose);
  o.seq(s.fixture_qpos);
  o.seq(s.touching);
}

void write(Out& o, const Step& m, uint32_t layout) {
  write(o, m.frame);
  o.seq(m.proprio);
  o.seq(m.action);
  o.put(m.logprob);
  write(o, m.state);
  if (layout >= 3) o.put_bool(m.human);
}

void write(Out& o, const Trajectory& m, uint32_t layout) {
  o.count(m.steps.size());
  for (const auto& s : m.steps) write(o, s, layout);
  o.put(m.reward);
  o.put_bool(m.success);
  o.str(m.termination);
  o.count(m.relabel_frames.size());
  for (const auto& f : m.relabel_frames) write(o, f);
  o.seq(m.relabel_frame_steps);
  write(o, m.final_state);
}

}  // namespace

std::vector<uint8_t> encode(const TrajectoryGroup& m, uint32_t layout) {
  Out o;
  o.put(m.schema_version);
  o.str(m.experiment);
  o.str(m.group_id);
  o.put(static_cast<int32_t>(m.kind));
  o.str(m.actor_id);
  o.put(m.policy_version);
  o.str(m.task_id);
  o.str(m.instruction);
  o.strings(m.scene_objects);
  o.strings(m.fixture_joints);
  o.put(m.initial_state);
  o.put(m.created_ns);
  o.count(m.trajectories.size());
  for (const auto& t : m.trajectories) write(o, t, layout);
  if (layout >= 3) {
    o.str(m.incarnation);
    o.count(m.settings.size());
    for (const auto& s : m.settings) {
      o.str(s.key);
      o.str(s.value);
    }
  }
  return o.finish();
}

std::vector<uint8_t> encode(const HindsightGroup& m, uint32_t layout) {
  Out o;
  o.put(m.schema_version);
  o.str(m.experiment);
  o.str(m.group_id);
  o.put(m.policy_version);
  o.put(static_cast<int32_t>(m.status));
  o.put(static_cast<int32_t>(m.mode));
  o.put(m.anchor_index);
  o.str(m.original_instruction);
  o.str(m.instruction);
  o.seq(m.rewards);
  o.str(m.reasoning);
  o.str(m.backend);
  o.put(m.latency_s);
  o.put(m.queries);
  o.str(m.relabeler_id);
  o.str(m.error);
  o.put(m.created_ns);
  if (layout >= 3) o.put(m.group_digest);
  return o.finish();
}

std::vector<uint8_t> encode(const PolicyWeights& m, uint32_t) {
  Out o;
  o.put(m.schema_version);
  o.str(m.experiment);
  o.put(m.version);
  o.str(m.architecture);
  o.str(m.architecture_hash);
  o.seq(m.parameters);
  o.put(m.checksum);
  o.str(m.learner_id);
  o.put(m.created_ns);
  return o.finish();
}

std::vector<uint8_t> encode(const Status& m, uint32_t layout) {
  Out o;
  o.put(m.schema_version);
  o.str(m.experiment);
  o.str(m.role);
  o.str(m.process_id);
  o.put(static_cast<int32_t>(m.state));
  o.str(m.host);
  o.put(m.pid);
  o.put(m.seq);
  o.put(m.time_ns);
  o.count(m.counters.size());
  for (const auto& c : m.counters) {
    o.str(c.name);
    o.put(c.value);
  }
  o.str(m.last_error);
  if (layout >= 3) {
    o.str(m.incarnation);
    o.put(m.started_ns);
  }
  return o.finish();
}

std::vector<uint8_t> encode(const WorkOrder& m, uint32_t) {
  Out o;
  o.put(m.schema_version);
  o.str(m.experiment);
  o.put(m.step);
  o.put(m.min_version);
  o.count(m.items.size());
  for (const auto& w : m.items) {
    o.str(w.actor_id);
    o.seq(w.draws);
  }
  o.str(m.learner_id);
  o.put(m.learner_started_ns);
  o.put(m.created_ns);
  return o.finish();
}

}  // namespace lfh::cdr
