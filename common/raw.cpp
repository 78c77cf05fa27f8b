#include "common/raw.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "common/error.hpp"

namespace lfh {
namespace {

// Cyclone 0.10 has no public call that returns a topic's sertype (dds_get_entity_sertype came
// in 0.11), and dds_forwardcdr needs one. A local loop-back finds it: a writer and a reader of
// the topic in a partition of their own, one zero-initialised sample through them, and the
// received serdata names the topic's sertype. No remote reader is in that partition, so
// nothing leaves the process but the discovery of the two endpoints, deleted at once.
const ddsi_sertype* probe_sertype(Participant& p, TopicId id) {
  static std::atomic<int> counter{0};
  const TopicInfo& info = topic_info(id);
  const std::string partition = "lfh.sertype-probe." + std::to_string(getpid()) + "." + std::to_string(counter++);
  Qos pq;
  dds_qset_partition1(pq.get(), partition.c_str());
  Entity pub(dds_check(dds_create_publisher(p.handle(), pq.get(), nullptr), "dds_create_publisher(probe)"));
  Entity sub(dds_check(dds_create_subscriber(p.handle(), pq.get(), nullptr), "dds_create_subscriber(probe)"));
  const dds_entity_t topic = p.topic(id);
  // The topic's own profiles: other processes' endpoints then differ from the probe's only in
  // partition, which readers do not report as a QoS problem.
  Entity w(
      dds_check(dds_create_writer(pub.get(), topic, qos::writer_for(id).get(), nullptr), "dds_create_writer(probe)"));
  Entity r(
      dds_check(dds_create_reader(sub.get(), topic, qos::reader_for(id).get(), nullptr), "dds_create_reader(probe)"));
  std::unique_ptr<void, decltype(&std::free)> sample(std::calloc(1, info.descriptor->m_size), &std::free);
  dds_check(dds_write(w.get(), sample.get()), std::string("dds_write(probe ") + info.name + ")");
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t si;
  const int n = dds_check(dds_takecdr(r.get(), &sd, 1, &si, DDS_ANY_STATE), "dds_takecdr(probe)");
  if (n != 1 || sd == nullptr)
    throw Error(std::string("raw writer for ") + info.name + ": sertype probe got no sample");
  const ddsi_sertype* type = sd->type;
  ddsi_serdata_unref(sd);
  return type;
}

}  // namespace

RawReader::RawReader(Participant& p, TopicId topic, const Qos& qos) : topic_(topic) {
  const TopicInfo& info = topic_info(topic);
  reader_ = Entity(dds_check(dds_create_reader(p.subscriber(), p.topic(topic), qos.get(), nullptr),
                             std::string("dds_create_reader(raw ") + info.name + ")"));
  waitset_ = Entity(dds_check(dds_create_waitset(p.handle()), "dds_create_waitset"));
  condition_ = dds_check(dds_create_readcondition(reader_.get(), DDS_ANY_STATE), "dds_create_readcondition");
  dds_check(dds_waitset_attach(waitset_.get(), condition_, 0), "dds_waitset_attach");
}

std::vector<RawSample> RawReader::take(std::chrono::milliseconds timeout, size_t max) {
  std::vector<RawSample> out;
  if (timeout.count() > 0 && !wait_for_data(waitset_.get(), timeout)) {
    report_incompatible_qos(reader_.get(), topic_info(topic_).name);
    return out;
  }
  std::vector<ddsi_serdata*> sds(max, nullptr);
  std::vector<dds_sample_info_t> infos(max);
  const int n =
      dds_check(dds_takecdr(reader_.get(), sds.data(), static_cast<uint32_t>(max), infos.data(), DDS_ANY_STATE),
                std::string("dds_takecdr(") + topic_info(topic_).name + ")");
  const int64_t now = dds_time();
  for (int i = 0; i < n; ++i) {
    if (infos[i].valid_data) {
      RawSample s;
      s.cdr.resize(ddsi_serdata_size(sds[i]));
      ddsi_serdata_to_ser(sds[i], 0, s.cdr.size(), s.cdr.data());
      s.source_time_ns = infos[i].source_timestamp;
      s.receive_time_ns = now;
      out.push_back(std::move(s));
    }
    ddsi_serdata_unref(sds[i]);
  }
  return out;
}

RawWriter::RawWriter(Participant& p, TopicId topic, const Qos& qos) : topic_(topic) {
  const TopicInfo& info = topic_info(topic);
  writer_ = Entity(p.create_writer(topic, qos.get(), std::string("raw ") + info.name));
  sertype_ = probe_sertype(p, topic);
}

void RawWriter::write(const uint8_t* cdr, size_t size, int64_t source_time_ns) {
  const char* name = topic_info(topic_).name;
  if (size < 4)
    throw Error(std::string("raw write to ") + name + ": sample of " + std::to_string(size) +
                " bytes has no CDR header");
  ddsrt_iovec_t iov;
  iov.iov_base = const_cast<uint8_t*>(cdr);
  iov.iov_len = static_cast<ddsrt_iov_len_t>(size);
  ddsi_serdata* sd = ddsi_serdata_from_ser_iov(sertype_, SDK_DATA, 1, &iov, size);
  if (sd == nullptr)
    throw Error(std::string("raw write to ") + name + ": the bytes do not deserialize as " +
                topic_info(topic_).type_name);
  sd->statusinfo = 0;
  sd->timestamp.v = source_time_ns;
  // dds_forwardcdr takes over the serdata reference, on success and on failure.
  const dds_return_t rc = dds_forwardcdr(writer_.get(), sd);
  if (rc == DDS_RETCODE_TIMEOUT)
    throw DdsError(
        std::string("dds_forwardcdr(") + name + "): readers did not accept the sample within max_blocking_time", rc);
  dds_check(rc, std::string("dds_forwardcdr(") + name + ")");
}

}  // namespace lfh
