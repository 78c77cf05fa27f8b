// The five topics: names, types, QoS profiles named for their use, and typed readers and
// writers over lfh's C++ message types. The algorithm code sees only these.
#pragma once

#include <atomic>
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/dds.hpp"
#include "common/messages.hpp"

namespace lfh {

enum class TopicId { TrajectoryGroup = 0, HindsightGroup = 1, PolicyWeights = 2, Status = 3, WorkOrder = 4 };

struct TopicInfo {
  TopicId id;
  const char* name;        // DDS topic name, e.g. "lfh/TrajectoryGroup"
  const char* short_name;  // e.g. "TrajectoryGroup"
  const char* type_name;   // IDL type, e.g. "lfh::TrajectoryGroup"
  const dds_topic_descriptor_t* descriptor;
  bool keyed;
};

const std::vector<TopicInfo>& all_topics();
const TopicInfo& topic_info(TopicId id);
// Accepts the DDS name or the short name; nullopt for anything else.
std::optional<TopicId> topic_from_name(const std::string& name);

template <class Msg>
constexpr TopicId topic_of();
template <>
constexpr TopicId topic_of<TrajectoryGroup>() {
  return TopicId::TrajectoryGroup;
}
template <>
constexpr TopicId topic_of<HindsightGroup>() {
  return TopicId::HindsightGroup;
}
template <>
constexpr TopicId topic_of<PolicyWeights>() {
  return TopicId::PolicyWeights;
}
template <>
constexpr TopicId topic_of<Status>() {
  return TopicId::Status;
}
template <>
constexpr TopicId topic_of<WorkOrder>() {
  return TopicId::WorkOrder;
}

// ---------------------------------------------------------------- QoS profiles
namespace qos {
// Trajectory streams (TrajectoryGroup, HindsightGroup): reliable, keep-all, bounded by resource
// limits so that a slow reader applies back-pressure instead of losing groups.
Qos stream_writer();
Qos stream_reader();
// PolicyWeights: reliable, transient-local, keep-last 1 per writer (+ matching
// durability_service), so a late joiner gets each writer's newest version; the reader keeps 8,
// so that a stray writer's sample cannot replace the learner's before it is taken. WorkOrder has
// the writer's profile and a reader of depth 1 (one learner writes it).
Qos weights_writer();
Qos weights_reader();
// Status heartbeats: reliable, transient-local, keep-last 1 per process.
Qos status_writer();
Qos status_reader();
// The profile of each topic.
Qos writer_for(TopicId id);
Qos reader_for(TopicId id);
// A recorder keeps every sample it is offered, historical ones included.
Qos recorder_reader(TopicId id);
// The writer profile of a topic as key/value text (recorded in MCAP channel metadata).
std::map<std::string, std::string> describe(TopicId id);
}  // namespace qos

// ---------------------------------------------------------------- typed endpoints

template <class Msg>
class Writer {
 public:
  explicit Writer(Participant& p);
  Writer(Participant& p, const Qos& qos);
  // Publishes one sample. A reliable writer blocked longer than max_blocking_time throws a
  // DdsError saying so. Stream samples are unregistered after writing (each group is a new
  // instance that is never updated), so instance state does not grow.
  void write(const Msg& m);
  // Waits until every matched reader has acknowledged what was written, so that a process
  // leaving the domain does not take its last samples with it. False, with a warning naming the
  // topic and Cyclone's return code, when some reader had not within `timeout`.
  bool flush(std::chrono::milliseconds timeout) const;
  bool wait_for_readers(size_t n, std::chrono::milliseconds timeout) const {
    return wait_for_matches(writer_.get(), n, timeout);
  }
  dds_entity_t handle() const { return writer_.get(); }

 private:
  Entity writer_;
  bool unregister_after_write_;
};

template <class Msg>
class Reader {
 public:
  explicit Reader(Participant& p);
  Reader(Participant& p, const Qos& qos);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Waits up to `timeout` for data, then takes up to `max` samples. Samples of another schema
  // version are skipped (counted, and logged once per writer); so are dispose/unregister
  // notifications.
  std::vector<Msg> take(std::chrono::milliseconds timeout, size_t max = 16);
  size_t matched_writers() const { return matched_count(reader_.get()); }
  bool wait_for_writers(size_t n, std::chrono::milliseconds timeout) const {
    return wait_for_matches(reader_.get(), n, timeout);
  }
  uint64_t schema_mismatches() const { return schema_mismatches_; }
  dds_entity_t handle() const { return reader_.get(); }

 private:
  void report_qos_problems();
  std::string topic_name_;
  Entity reader_;
  Entity waitset_;
  std::map<dds_instance_handle_t, bool> warned_writers_;
  uint64_t schema_mismatches_ = 0;
};

// Waits on a reader's read condition: true when data (or an instance change) is available.
bool wait_for_data(dds_entity_t waitset, std::chrono::milliseconds timeout);
// Logs (once per change) a writer offering incompatible QoS to `reader`, naming the topic and
// the policy; Cyclone drops such matches silently otherwise.
void report_incompatible_qos(dds_entity_t reader, const std::string& topic);

}  // namespace lfh
