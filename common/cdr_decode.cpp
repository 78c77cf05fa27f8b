#include "common/cdr_decode.hpp"

#include <cstring>
#include <optional>
#include <string>
#include <vector>

namespace lfh::cdr {
namespace {

// XCDR1: primitives aligned to their size (at most 8) from the start of the body, which
// follows the 4-byte encapsulation header. Strings: uint32 length counting the NUL, then the
// bytes and the NUL. Sequences: uint32 count, then the elements. Final structs: members in
// order, nothing else.
class In {
 public:
  In(const uint8_t* body, size_t size) : p_(body), n_(size) {}
  bool ok() const { return ok_; }

  template <class T>
  T get() {
    align(sizeof(T) > 8 ? 8 : sizeof(T));
    T v{};
    if (!need(sizeof(T))) return v;
    std::memcpy(&v, p_ + i_, sizeof(T));
    i_ += sizeof(T);
    return v;
  }
  bool get_bool() { return get<uint8_t>() != 0; }
  std::string str() {
    const uint32_t len = get<uint32_t>();
    if (len == 0) ok_ = false;  // a CDR string holds at least its NUL
    if (!need(len)) return {};
    std::string s(reinterpret_cast<const char*>(p_ + i_), len - 1);
    i_ += len;
    return s;
  }
  template <class T>
  void seq(std::vector<T>& v) {
    const uint32_t count = get<uint32_t>();
    if (count == 0) {
      v.clear();
      return;
    }
    align(sizeof(T) > 8 ? 8 : sizeof(T));
    if (!need(size_t{count} * sizeof(T))) return;
    v.resize(count);
    std::memcpy(v.data(), p_ + i_, size_t{count} * sizeof(T));
    i_ += size_t{count} * sizeof(T);
  }
  std::vector<std::string> strings() {
    const uint32_t count = get<uint32_t>();
    std::vector<std::string> v;
    if (!need(size_t{count} * 5)) return v;  // each string takes at least 5 bytes
    v.reserve(count);
    for (uint32_t k = 0; k < count && ok_; ++k) v.push_back(str());
    return v;
  }
  // Count of a sequence of structs, checked against a lower bound on each element's size.
  uint32_t count(size_t min_elem_bytes) {
    const uint32_t c = get<uint32_t>();
    if (ok_ && size_t{c} * min_elem_bytes > n_ - i_) ok_ = false;
    return ok_ ? c : 0;
  }

 private:
  void align(size_t a) {
    const size_t pad = (a - (i_ % a)) % a;
    if (need(pad)) i_ += pad;
  }
  bool need(size_t k) {
    if (!ok_ || n_ - i_ < k) ok_ = false;
    return ok_;
  }
  const uint8_t* p_;
  size_t n_;
  size_t i_ = 0;
  bool ok_ = true;
};

template <class E>
E get_enum(In& in) {
  return static_cast<E>(in.get<int32_t>());
}

void read(In& in, Image& m) {
  m.width = in.get<uint16_t>();
  m.height = in.get<uint16_t>();
  m.channels = in.get<uint16_t>();
  m.encoding = get_enum<ImageEncoding>(in);
  in.seq(m.data);
}

// `layout`: the schema version the bytes were written in (3 appended fields; before, they
// keep their defaults).
void read(In& in, Step& m, uint32_t layout) {
  read(in, m.frame);
  in.seq(m.proprio);
  in.seq(m.action);
  m.logprob = in.get<float>();
  in.seq(m.state.object_pose);
  in.seq(m.state.fixture_qpos);
  in.seq(m.state.touching);
  m.human = layout >= 3 && in.get_bool();
}

void read(In& in, Trajectory& m, uint32_t layout) {
  m.steps.resize(in.count(4 * 4));
  for (auto& s : m.steps) read(in, s, layout);
  m.reward = in.get<float>();
  m.success = in.get_bool();
  m.termination = in.str();
  m.relabel_frames.resize(in.count(4 * 3));
  for (auto& f : m.relabel_frames) read(in, f);
  in.seq(m.relabel_frame_steps);
  in.seq(m.final_state.object_pose);
  in.seq(m.final_state.fixture_qpos);
  in.seq(m.final_state.touching);
}

// The body after the encapsulation header, or nothing for an encoding this decoder does not read.
std::optional<In> body(const uint8_t* data, size_t size) {
  if (!decodable(data, size)) return std::nullopt;
  return In(data + 4, size - 4);
}

}  // namespace

uint32_t schema_version(const uint8_t* data, size_t size) {
  uint32_t v = 0;
  if (size >= 8) std::memcpy(&v, data + 4, 4);  // the first member of every topic type
  return v;
}

bool decodable(const uint8_t* data, size_t size) {
  return size >= 4 && data[0] == 0x00 && data[1] == 0x01;  // CDR_LE
}

bool decode(const uint8_t* data, size_t size, TrajectoryGroup& m) {
  auto opened = body(data, size);
  if (!opened) return false;
  In& in = *opened;
  m.schema_version = in.get<uint32_t>();
  m.experiment = in.str();
  m.group_id = in.str();
  m.kind = get_enum<GroupKind>(in);
  m.actor_id = in.str();
  m.policy_version = in.get<uint64_t>();
  m.task_id = in.str();
  m.instruction = in.str();
  m.scene_objects = in.strings();
  m.fixture_joints = in.strings();
  m.initial_state = in.get<uint64_t>();
  m.created_ns = in.get<int64_t>();
  m.trajectories.resize(in.count(4 * 5));
  for (auto& t : m.trajectories) read(in, t, m.schema_version);
  if (m.schema_version >= 3) {
    m.incarnation = in.str();
    m.settings.resize(in.count(5 + 5));
    for (auto& s : m.settings) {
      s.key = in.str();
      s.value = in.str();
    }
  }
  return in.ok();
}

bool decode(const uint8_t* data, size_t size, HindsightGroup& m) {
  auto opened = body(data, size);
  if (!opened) return false;
  In& in = *opened;
  m.schema_version = in.get<uint32_t>();
  m.experiment = in.str();
  m.group_id = in.str();
  m.policy_version = in.get<uint64_t>();
  m.status = get_enum<HindsightStatus>(in);
  m.mode = get_enum<RelabelMode>(in);
  m.anchor_index = in.get<int32_t>();
  m.original_instruction = in.str();
  m.instruction = in.str();
  in.seq(m.rewards);
  m.reasoning = in.str();
  m.backend = in.str();
  m.latency_s = in.get<double>();
  m.queries = in.get<uint32_t>();
  m.relabeler_id = in.str();
  m.error = in.str();
  m.created_ns = in.get<int64_t>();
  if (m.schema_version >= 3) m.group_digest = in.get<uint64_t>();
  return in.ok();
}

bool decode(const uint8_t* data, size_t size, PolicyWeights& m) {
  auto opened = body(data, size);
  if (!opened) return false;
  In& in = *opened;
  m.schema_version = in.get<uint32_t>();
  m.experiment = in.str();
  m.version = in.get<uint64_t>();
  m.architecture = in.str();
  m.architecture_hash = in.str();
  in.seq(m.parameters);
  m.checksum = in.get<uint64_t>();
  m.learner_id = in.str();
  m.created_ns = in.get<int64_t>();
  return in.ok();
}

bool decode(const uint8_t* data, size_t size, Status& m) {
  auto opened = body(data, size);
  if (!opened) return false;
  In& in = *opened;
  m.schema_version = in.get<uint32_t>();
  m.experiment = in.str();
  m.role = in.str();
  m.process_id = in.str();
  m.state = get_enum<ProcessState>(in);
  m.host = in.str();
  m.pid = in.get<int32_t>();
  m.seq = in.get<uint64_t>();
  m.time_ns = in.get<int64_t>();
  m.counters.resize(in.count(5 + 8));
  for (auto& c : m.counters) {
    c.name = in.str();
    c.value = in.get<double>();
  }
  m.last_error = in.str();
  if (m.schema_version >= 3) {
    m.incarnation = in.str();
    m.started_ns = in.get<int64_t>();
  }
  return in.ok();
}

bool decode(const uint8_t* data, size_t size, WorkOrder& m) {
  auto opened = body(data, size);
  if (!opened) return false;
  In& in = *opened;
  m.schema_version = in.get<uint32_t>();
  m.experiment = in.str();
  m.step = in.get<uint64_t>();
  m.min_version = in.get<uint64_t>();
  m.items.resize(in.count(5 + 4));
  for (auto& w : m.items) {
    w.actor_id = in.str();
    in.seq(w.draws);
  }
  m.learner_id = in.str();
  m.learner_started_ns = in.get<int64_t>();
  m.created_ns = in.get<int64_t>();
  return in.ok();
}

}  // namespace lfh::cdr
