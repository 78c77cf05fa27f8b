#include "common/topics.hpp"

#include <spdlog/spdlog.h>

#include <dds/ddsi/ddsi_serdata.h>

#include "common/cdr_decode.hpp"
#include "common/error.hpp"
#include "common/messages_dds.hpp"

static_assert(lfh::kSchemaVersion == lfh_SCHEMA_VERSION, "messages.hpp and lfh.idl disagree on the schema version");

namespace lfh {

const std::vector<TopicInfo>& all_topics() {
  static const std::vector<TopicInfo> topics = {
      {TopicId::TrajectoryGroup, "lfh/TrajectoryGroup", "TrajectoryGroup", "lfh::TrajectoryGroup",
       &lfh_TrajectoryGroup_desc, true},
      {TopicId::HindsightGroup, "lfh/HindsightGroup", "HindsightGroup", "lfh::HindsightGroup", &lfh_HindsightGroup_desc,
       true},
      {TopicId::PolicyWeights, "lfh/PolicyWeights", "PolicyWeights", "lfh::PolicyWeights", &lfh_PolicyWeights_desc,
       false},
      {TopicId::Status, "lfh/Status", "Status", "lfh::Status", &lfh_Status_desc, true},
      {TopicId::WorkOrder, "lfh/WorkOrder", "WorkOrder", "lfh::WorkOrder", &lfh_WorkOrder_desc, false},
  };
  return topics;
}

const TopicInfo& topic_info(TopicId id) { return all_topics().at(static_cast<size_t>(id)); }

std::optional<TopicId> topic_from_name(const std::string& name) {
  for (const auto& t : all_topics())
    if (name == t.name || name == t.short_name) return t.id;
  return std::nullopt;
}

// ---------------------------------------------------------------- QoS profiles
namespace qos {
namespace {
constexpr int32_t kStreamWriterDepth = 64;   // groups a writer keeps for readers still catching up
constexpr int32_t kStreamReaderDepth = 256;  // groups a reader buffers before back-pressure
constexpr dds_duration_t kMaxBlocking = DDS_SECS(10);
}  // namespace

Qos stream_writer() {
  Qos q;
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, kMaxBlocking);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(q.get(), kStreamWriterDepth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return q;
}

Qos stream_reader() {
  Qos q;
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, kMaxBlocking);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(q.get(), kStreamReaderDepth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return q;
}

Qos weights_writer() {
  Qos q;
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, kMaxBlocking);
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability_service(q.get(), 0, DDS_HISTORY_KEEP_LAST, 1, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED);
  return q;
}

namespace {

// Keep-last 1 per writer is the topic's contract, but the reader keeps a few: PolicyWeights has
// one instance, so with depth 1 a stray publisher's sample delivered right after the learner's
// (both transient-local, to a late-joining actor) would replace it before the actor takes it,
// and the actor, refusing the stray, would wait forever. The actor takes them in order and its
// rules (experiment, creation time) choose.
Qos weights_reader_of_depth(int depth) {
  Qos q;
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, kMaxBlocking);
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  return q;
}

}  // namespace

Qos weights_reader() { return weights_reader_of_depth(8); }

Qos status_writer() {
  Qos q;
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  return q;
}

Qos status_reader() {
  Qos q;
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  return q;
}

Qos writer_for(TopicId id) {
  switch (id) {
    case TopicId::PolicyWeights:
    case TopicId::WorkOrder:
      return weights_writer();
    case TopicId::Status:
      return status_writer();
    default:
      return stream_writer();
  }
}

Qos reader_for(TopicId id) {
  switch (id) {
    case TopicId::PolicyWeights:
      return weights_reader();
    case TopicId::WorkOrder:
      return weights_reader_of_depth(1);
    case TopicId::Status:
      return status_reader();
    default:
      return stream_reader();
  }
}

Qos recorder_reader(TopicId id) {
  Qos q = reader_for(id);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(q.get(), kStreamReaderDepth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return q;
}

std::map<std::string, std::string> describe(TopicId id) {
  switch (id) {
    case TopicId::PolicyWeights:
    case TopicId::WorkOrder:
      return {{"reliability", "reliable"}, {"durability", "transient_local"}, {"history", "keep_last"}, {"depth", "1"}};
    case TopicId::Status:
      return {{"reliability", "reliable"}, {"durability", "transient_local"}, {"history", "keep_last"}, {"depth", "1"}};
    default:
      return {{"reliability", "reliable"},
              {"durability", "volatile"},
              {"history", "keep_all"},
              {"max_samples", std::to_string(kStreamWriterDepth)}};
  }
}
}  // namespace qos

// ---------------------------------------------------------------- typed endpoints

template <class Msg>
Writer<Msg>::Writer(Participant& p) : Writer(p, qos::writer_for(topic_of<Msg>())) {}

template <class Msg>
Writer<Msg>::Writer(Participant& p, const Qos& q) {
  const TopicInfo& info = topic_info(topic_of<Msg>());
  writer_ = Entity(p.create_writer(info.id, q.get(), info.name));
  unregister_after_write_ = info.id == TopicId::TrajectoryGroup || info.id == TopicId::HindsightGroup;
}

template <class Msg>
void Writer<Msg>::write(const Msg& m) {
  const char* name = topic_info(topic_of<Msg>()).name;
  Arena arena;
  typename CType<Msg>::type c{};
  to_c(m, c, arena);
  const dds_return_t rc = dds_write(writer_.get(), &c);
  if (rc == DDS_RETCODE_TIMEOUT)
    throw DdsError(std::string("dds_write(") + name + "): readers did not accept the sample within max_blocking_time",
                   rc);
  dds_check(rc, std::string("dds_write(") + name + ")");
  if (unregister_after_write_)
    dds_check(dds_unregister_instance(writer_.get(), &c), std::string("dds_unregister_instance(") + name + ")");
}

template <class Msg>
bool Writer<Msg>::flush(std::chrono::milliseconds timeout) const {
  const dds_return_t rc = dds_wait_for_acks(writer_.get(), DDS_MSECS(timeout.count()));
  if (rc == DDS_RETCODE_OK) return true;
  spdlog::warn("{}: not every reader acknowledged the last samples within {} ms ({})", topic_info(topic_of<Msg>()).name,
               timeout.count(), dds_strretcode(rc));
  return false;
}

template <class Msg>
Reader<Msg>::Reader(Participant& p) : Reader(p, qos::reader_for(topic_of<Msg>())) {}

template <class Msg>
Reader<Msg>::Reader(Participant& p, const Qos& q) {
  const TopicInfo& info = topic_info(topic_of<Msg>());
  topic_name_ = info.name;
  reader_ = Entity(dds_check(dds_create_reader(p.subscriber(), p.topic(info.id), q.get(), nullptr),
                             "dds_create_reader(" + topic_name_ + ")"));
  waitset_ = Entity(dds_check(dds_create_waitset(p.handle()), "dds_create_waitset"));
  const dds_entity_t cond = dds_check(dds_create_readcondition(reader_.get(), DDS_ANY_STATE),
                                      "dds_create_readcondition(" + topic_name_ + ")");
  dds_check(dds_waitset_attach(waitset_.get(), cond, 0), "dds_waitset_attach");
  dds_check(dds_set_status_mask(reader_.get(), DDS_REQUESTED_INCOMPATIBLE_QOS_STATUS), "dds_set_status_mask");
}

template <class Msg>
Reader<Msg>::~Reader() {
  waitset_.reset();  // before the reader, whose read condition it holds
  reader_.reset();
}

namespace {

// Cyclone's own deserializer, for encodings cdr::decode does not read (e.g. XCDR2 from another
// vendor's writer): into the generated C type, then copied.
template <class Msg>
bool deserialize_with_cyclone(const ddsi_serdata* sd, Msg& out) {
  typename CType<Msg>::type c{};
  const bool ok = ddsi_serdata_to_sample(sd, &c, nullptr, nullptr);
  if (ok) from_c(c, out);
  dds_sample_free(&c, CType<Msg>::desc(), DDS_FREE_CONTENTS);
  return ok;
}

}  // namespace

template <class Msg>
std::vector<Msg> Reader<Msg>::take(std::chrono::milliseconds timeout, size_t max) {
  std::vector<Msg> out;
  if (!wait_for_data(waitset_.get(), timeout)) {
    report_incompatible_qos(reader_.get(), topic_name_);
    return out;
  }
  // Serialized samples, decoded straight into C++ values from Cyclone's buffer (one copy).
  std::vector<ddsi_serdata*> sds(max, nullptr);
  std::vector<dds_sample_info_t> infos(max);
  const int n =
      dds_check(dds_takecdr(reader_.get(), sds.data(), static_cast<uint32_t>(max), infos.data(), DDS_ANY_STATE),
                "dds_takecdr(" + topic_name_ + ")");
  for (int i = 0; i < n; ++i) {
    ddsi_serdata* sd = sds[i];
    if (infos[i].valid_data) {
      const uint32_t size = ddsi_serdata_size(sd);
      ddsrt_iovec_t iov{};
      ddsi_serdata* ref = ddsi_serdata_to_ser_ref(sd, 0, size, &iov);
      const auto* bytes = static_cast<const uint8_t*>(iov.iov_base);
      const bool contiguous = iov.iov_len == size;
      const uint32_t version = contiguous ? cdr::schema_version(bytes, size) : 0;
      Msg m;
      bool ok = false;
      if (contiguous && version != kSchemaVersion) {
        ++schema_mismatches_;
        if (!warned_writers_[infos[i].publication_handle]) {
          warned_writers_[infos[i].publication_handle] = true;
          spdlog::error(
              "{}: skipping a sample of schema version {} (this build reads version {}); further ones from "
              "that writer are skipped silently",
              topic_name_, version, kSchemaVersion);
        }
      } else if (contiguous && cdr::decodable(bytes, size)) {
        ok = cdr::decode(bytes, size, m);
        if (!ok) spdlog::error("{}: skipping a malformed sample of {} bytes", topic_name_, size);
      } else {
        ok = deserialize_with_cyclone(sd, m) && m.schema_version == kSchemaVersion;
        if (!ok) spdlog::error("{}: skipping a sample Cyclone could not deserialize ({} bytes)", topic_name_, size);
      }
      ddsi_serdata_to_ser_unref(ref, &iov);
      if (ok) out.push_back(std::move(m));
    }
    ddsi_serdata_unref(sd);
  }
  return out;
}

bool wait_for_data(dds_entity_t waitset, std::chrono::milliseconds timeout) {
  const dds_return_t rc = dds_waitset_wait(waitset, nullptr, 0, DDS_MSECS(timeout.count()));
  return dds_check(rc, "dds_waitset_wait") > 0;
}

const char* qos_policy_name(int id) {
  switch (id) {
    case DDS_DURABILITY_QOS_POLICY_ID:
      return "durability";
    case DDS_PRESENTATION_QOS_POLICY_ID:
      return "presentation";
    case DDS_DEADLINE_QOS_POLICY_ID:
      return "deadline";
    case DDS_LATENCYBUDGET_QOS_POLICY_ID:
      return "latency budget";
    case DDS_OWNERSHIP_QOS_POLICY_ID:
      return "ownership";
    case DDS_LIVELINESS_QOS_POLICY_ID:
      return "liveliness";
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return "reliability";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID:
      return "destination order";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return "data representation";
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID:
      return "type consistency";
    default:
      return "other";
  }
}

void report_incompatible_qos(dds_entity_t reader, const std::string& topic) {
  dds_requested_incompatible_qos_status_t st;
  if (dds_get_requested_incompatible_qos_status(reader, &st) != DDS_RETCODE_OK) return;
  // Cyclone counts a writer in another partition as a PARTITION mismatch: that is isolation
  // working as meant, not a problem.
  if (st.total_count_change > 0 && st.last_policy_id != DDS_PARTITION_QOS_POLICY_ID)
    spdlog::error("{}: a writer offers QoS incompatible with this reader ({} policy); it will not be matched", topic,
                  qos_policy_name(static_cast<int>(st.last_policy_id)));
}

template class Writer<TrajectoryGroup>;
template class Writer<HindsightGroup>;
template class Writer<PolicyWeights>;
template class Writer<Status>;
template class Writer<WorkOrder>;
template class Reader<TrajectoryGroup>;
template class Reader<HindsightGroup>;
template class Reader<PolicyWeights>;
template class Reader<Status>;
template class Reader<WorkOrder>;

}  // namespace lfh
