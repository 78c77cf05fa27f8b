#include "common/messages_dds.hpp"

#include <string>

namespace lfh {
namespace {

// ---- C++ -> C views (no copy of bulk data)

char* cstr(const std::string& s) { return const_cast<char*>(s.c_str()); }

template <class Seq, class T>
void view(Seq& seq, const std::vector<T>& v) {
  seq._maximum = seq._length = static_cast<uint32_t>(v.size());
  seq._buffer = const_cast<T*>(v.data());
  seq._release = false;
}

void view_strings(dds_sequence_string& seq, const std::vector<std::string>& v, Arena& arena) {
  seq._maximum = seq._length = static_cast<uint32_t>(v.size());
  seq._buffer = arena.alloc<char*>(v.size());
  seq._release = false;
  for (size_t i = 0; i < v.size(); ++i) seq._buffer[i] = cstr(v[i]);
}

// A sequence of structs: allocate the C array in the arena and convert each element.
template <class Seq, class CElem, class Elem, class Fn>
void view_structs(Seq& seq, const std::vector<Elem>& v, Arena& arena, Fn&& convert) {
  seq._maximum = seq._length = static_cast<uint32_t>(v.size());
  seq._buffer = arena.alloc<CElem>(v.size());
  seq._release = false;
  for (size_t i = 0; i < v.size(); ++i) convert(v[i], seq._buffer[i]);
}

void to_c(const Image& in, lfh_Image& out) {
  out.width = in.width;
  out.height = in.height;
  out.channels = in.channels;
  out.encoding = static_cast<lfh_ImageEncoding>(in.encoding);
  view(out.data, in.data);
}

void to_c(const Step& in, lfh_Step& out) {
  to_c(in.frame, out.frame);
  view(out.proprio, in.proprio);
  view(out.action, in.action);
  out.logprob = in.logprob;
  view(out.state.object_pose, in.state.object_pose);
  view(out.state.fixture_qpos, in.state.fixture_qpos);
  view(out.state.touching, in.state.touching);
  out.human = in.human;
}

void to_c(const Trajectory& in, lfh_Trajectory& out, Arena& arena) {
  view_structs<dds_sequence_lfh_Step, lfh_Step>(out.steps, in.steps, arena,
                                                [](const Step& s, lfh_Step& c) { to_c(s, c); });
  out.reward = in.reward;
  out.success = in.success;
  out.termination = cstr(in.termination);
  view_structs<dds_sequence_lfh_Image, lfh_Image>(out.relabel_frames, in.relabel_frames, arena,
                                                  [](const Image& s, lfh_Image& c) { to_c(s, c); });
  view(out.relabel_frame_steps, in.relabel_frame_steps);
  view(out.final_state.object_pose, in.final_state.object_pose);
  view(out.final_state.fixture_qpos, in.final_state.fixture_qpos);
  view(out.final_state.touching, in.final_state.touching);
}

// ---- C -> C++ copies (tolerate NULL strings and empty sequences)

std::string str(const char* s) { return s ? std::string(s) : std::string(); }

template <class T, class Seq>
std::vector<T> copy(const Seq& seq) {
  if (seq._length == 0 || seq._buffer == nullptr) return {};
  return std::vector<T>(seq._buffer, seq._buffer + seq._length);
}

std::vector<std::string> copy_strings(const dds_sequence_string& seq) {
  std::vector<std::string> v;
  v.reserve(seq._length);
  for (uint32_t i = 0; i < seq._length; ++i) v.push_back(str(seq._buffer[i]));
  return v;
}

template <class Elem, class Seq, class Fn>
std::vector<Elem> copy_structs(const Seq& seq, Fn&& convert) {
  std::vector<Elem> v(seq._length);
  for (uint32_t i = 0; i < seq._length; ++i) convert(seq._buffer[i], v[i]);
  return v;
}

void from_c(const lfh_Image& in, Image& out) {
  out.width = in.width;
  out.height = in.height;
  out.channels = in.channels;
  out.encoding = static_cast<ImageEncoding>(in.encoding);
  out.data = copy<uint8_t>(in.data);
}

void from_c(const lfh_Step& in, Step& out) {
  from_c(in.frame, out.frame);
  out.proprio = copy<float>(in.proprio);
  out.action = copy<float>(in.action);
  out.logprob = in.logprob;
  out.state.object_pose = copy<float>(in.state.object_pose);
  out.state.fixture_qpos = copy<float>(in.state.fixture_qpos);
  out.state.touching = copy<uint8_t>(in.state.touching);
  out.human = in.human;
}

void from_c(const lfh_Trajectory& in, Trajectory& out) {
  out.steps = copy_structs<Step>(in.steps, [](const lfh_Step& c, Step& s) { from_c(c, s); });
  out.reward = in.reward;
  out.success = in.success;
  out.termination = str(in.termination);
  out.relabel_frames = copy_structs<Image>(in.relabel_frames, [](const lfh_Image& c, Image& s) { from_c(c, s); });
  out.relabel_frame_steps = copy<uint32_t>(in.relabel_frame_steps);
  out.final_state.object_pose = copy<float>(in.final_state.object_pose);
  out.final_state.fixture_qpos = copy<float>(in.final_state.fixture_qpos);
  out.final_state.touching = copy<uint8_t>(in.final_state.touching);
}

}  // namespace

void to_c(const TrajectoryGroup& in, lfh_TrajectoryGroup& out, Arena& arena) {
  out.schema_version = in.schema_version;
  out.experiment = cstr(in.experiment);
  out.group_id = cstr(in.group_id);
  out.kind = static_cast<lfh_GroupKind>(in.kind);
  out.actor_id = cstr(in.actor_id);
  out.policy_version = in.policy_version;
  out.task_id = cstr(in.task_id);
  out.instruction = cstr(in.instruction);
  view_strings(out.scene_objects, in.scene_objects, arena);
  view_strings(out.fixture_joints, in.fixture_joints, arena);
  out.initial_state = in.initial_state;
  out.created_ns = in.created_ns;
  view_structs<dds_sequence_lfh_Trajectory, lfh_Trajectory>(
      out.trajectories, in.trajectories, arena,
      [&arena](const Trajectory& t, lfh_Trajectory& c) { to_c(t, c, arena); });
  out.incarnation = cstr(in.incarnation);
  view_structs<dds_sequence_lfh_Setting, lfh_Setting>(out.settings, in.settings, arena,
                                                      [](const Setting& s, lfh_Setting& c) {
                                                        c.key = cstr(s.key);
                                                        c.value = cstr(s.value);
                                                      });
}

void to_c(const HindsightGroup& in, lfh_HindsightGroup& out, Arena&) {
  out.schema_version = in.schema_version;
  out.experiment = cstr(in.experiment);
  out.group_id = cstr(in.group_id);
  out.policy_version = in.policy_version;
  out.status = static_cast<lfh_HindsightStatus>(in.status);
  out.mode = static_cast<lfh_RelabelMode>(in.mode);
  out.anchor_index = in.anchor_index;
  out.original_instruction = cstr(in.original_instruction);
  out.instruction = cstr(in.instruction);
  view(out.rewards, in.rewards);
  out.reasoning = cstr(in.reasoning);
  out.backend = cstr(in.backend);
  out.latency_s = in.latency_s;
  out.queries = in.queries;
  out.relabeler_id = cstr(in.relabeler_id);
  out.error = cstr(in.error);
  out.created_ns = in.created_ns;
  out.group_digest = in.group_digest;
}

void to_c(const PolicyWeights& in, lfh_PolicyWeights& out, Arena&) {
  out.schema_version = in.schema_version;
  out.experiment = cstr(in.experiment);
  out.version = in.version;
  out.architecture = cstr(in.architecture);
  out.architecture_hash = cstr(in.architecture_hash);
  view(out.parameters, in.parameters);
  out.checksum = in.checksum;
  out.learner_id = cstr(in.learner_id);
  out.created_ns = in.created_ns;
}

void to_c(const Status& in, lfh_Status& out, Arena& arena) {
  out.schema_version = in.schema_version;
  out.experiment = cstr(in.experiment);
  out.role = cstr(in.role);
  out.process_id = cstr(in.process_id);
  out.state = static_cast<lfh_ProcessState>(in.state);
  out.host = cstr(in.host);
  out.pid = in.pid;
  out.seq = in.seq;
  out.time_ns = in.time_ns;
  view_structs<dds_sequence_lfh_Counter, lfh_Counter>(out.counters, in.counters, arena,
                                                      [](const Counter& s, lfh_Counter& c) {
                                                        c.name = cstr(s.name);
                                                        c.value = s.value;
                                                      });
  out.last_error = cstr(in.last_error);
  out.incarnation = cstr(in.incarnation);
  out.started_ns = in.started_ns;
}

void from_c(const lfh_TrajectoryGroup& in, TrajectoryGroup& out) {
  out.schema_version = in.schema_version;
  out.experiment = str(in.experiment);
  out.group_id = str(in.group_id);
  out.kind = static_cast<GroupKind>(in.kind);
  out.actor_id = str(in.actor_id);
  out.policy_version = in.policy_version;
  out.task_id = str(in.task_id);
  out.instruction = str(in.instruction);
  out.scene_objects = copy_strings(in.scene_objects);
  out.fixture_joints = copy_strings(in.fixture_joints);
  out.initial_state = in.initial_state;
  out.created_ns = in.created_ns;
  out.trajectories =
      copy_structs<Trajectory>(in.trajectories, [](const lfh_Trajectory& c, Trajectory& t) { from_c(c, t); });
  out.incarnation = str(in.incarnation);
  out.settings = copy_structs<Setting>(in.settings, [](const lfh_Setting& c, Setting& s) {
    s.key = str(c.key);
    s.value = str(c.value);
  });
}

void from_c(const lfh_HindsightGroup& in, HindsightGroup& out) {
  out.schema_version = in.schema_version;
  out.experiment = str(in.experiment);
  out.group_id = str(in.group_id);
  out.policy_version = in.policy_version;
  out.status = static_cast<HindsightStatus>(in.status);
  out.mode = static_cast<RelabelMode>(in.mode);
  out.anchor_index = in.anchor_index;
  out.original_instruction = str(in.original_instruction);
  out.instruction = str(in.instruction);
  out.rewards = copy<float>(in.rewards);
  out.reasoning = str(in.reasoning);
  out.backend = str(in.backend);
  out.latency_s = in.latency_s;
  out.queries = in.queries;
  out.relabeler_id = str(in.relabeler_id);
  out.error = str(in.error);
  out.created_ns = in.created_ns;
  out.group_digest = in.group_digest;
}

void to_c(const WorkOrder& in, lfh_WorkOrder& out, Arena& arena) {
  out.schema_version = in.schema_version;
  out.experiment = cstr(in.experiment);
  out.step = in.step;
  out.min_version = in.min_version;
  view_structs<dds_sequence_lfh_WorkItem, lfh_WorkItem>(out.items, in.items, arena,
                                                        [](const WorkItem& w, lfh_WorkItem& c) {
                                                          c.actor_id = cstr(w.actor_id);
                                                          view(c.draws, w.draws);
                                                        });
  out.learner_id = cstr(in.learner_id);
  out.learner_started_ns = in.learner_started_ns;
  out.created_ns = in.created_ns;
}

void from_c(const lfh_PolicyWeights& in, PolicyWeights& out) {
  out.schema_version = in.schema_version;
  out.experiment = str(in.experiment);
  out.version = in.version;
  out.architecture = str(in.architecture);
  out.architecture_hash = str(in.architecture_hash);
  out.parameters = copy<uint8_t>(in.parameters);
  out.checksum = in.checksum;
  out.learner_id = str(in.learner_id);
  out.created_ns = in.created_ns;
}

void from_c(const lfh_Status& in, Status& out) {
  out.schema_version = in.schema_version;
  out.experiment = str(in.experiment);
  out.role = str(in.role);
  out.process_id = str(in.process_id);
  out.state = static_cast<ProcessState>(in.state);
  out.host = str(in.host);
  out.pid = in.pid;
  out.seq = in.seq;
  out.time_ns = in.time_ns;
  out.counters = copy_structs<Counter>(in.counters, [](const lfh_Counter& c, Counter& s) {
    s.name = str(c.name);
    s.value = c.value;
  });
  out.last_error = str(in.last_error);
  out.incarnation = str(in.incarnation);
  out.started_ns = in.started_ns;
}

void from_c(const lfh_WorkOrder& in, WorkOrder& out) {
  out.schema_version = in.schema_version;
  out.experiment = str(in.experiment);
  out.step = in.step;
  out.min_version = in.min_version;
  out.items = copy_structs<WorkItem>(in.items, [](const lfh_WorkItem& c, WorkItem& w) {
    w.actor_id = str(c.actor_id);
    w.draws = copy<uint64_t>(c.draws);
  });
  out.learner_id = str(in.learner_id);
  out.learner_started_ns = in.learner_started_ns;
  out.created_ns = in.created_ns;
}

}  // namespace lfh
