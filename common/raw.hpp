// The raw-CDR path: samples as their serialized bytes (encapsulation header included), for
// recording and replay without deserializing. Reading uses dds_takecdr; writing builds a serdata
// from the bytes and sends it with dds_forwardcdr, which keeps the recorded source timestamp.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "common/dds.hpp"
#include "common/topics.hpp"

struct ddsi_sertype;

namespace lfh {

struct RawSample {
  std::vector<uint8_t> cdr;    // serialized sample, as on the wire
  int64_t source_time_ns = 0;  // the writer's timestamp
  int64_t receive_time_ns = 0;
};

class RawReader {
 public:
  RawReader(Participant& p, TopicId topic, const Qos& qos);
  // Waits up to `timeout`, then takes up to `max` samples (valid data only).
  std::vector<RawSample> take(std::chrono::milliseconds timeout, size_t max = 16);
  dds_entity_t handle() const { return reader_.get(); }
  dds_entity_t condition() const { return condition_; }  // its read condition, for other waitsets
  TopicId topic() const { return topic_; }

 private:
  TopicId topic_;
  Entity reader_;
  Entity waitset_;
  dds_entity_t condition_ = 0;  // owned by reader_
};

class RawWriter {
 public:
  RawWriter(Participant& p, TopicId topic, const Qos& qos);
  // Publishes serialized bytes with the given source timestamp.
  void write(const uint8_t* cdr, size_t size, int64_t source_time_ns);
  dds_entity_t handle() const { return writer_.get(); }
  TopicId topic() const { return topic_; }

 private:
  TopicId topic_;
  Entity writer_;
  const ddsi_sertype* sertype_ = nullptr;  // owned by the topic, which outlives this writer
};

}  // namespace lfh
