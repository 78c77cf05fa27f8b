#include "common/recording.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <memory>
#include <thread>

#include "common/cdr_decode.hpp"
#include "common/cdr_encode.hpp"
#include "common/error.hpp"
#include "common/raw.hpp"
#include "common/shutdown.hpp"
#include "lfh_idl_text.hpp"

namespace lfh::recording {
namespace {

std::vector<TopicId> or_all(const std::vector<TopicId>& v) {
  if (!v.empty()) return v;
  std::vector<TopicId> all;
  for (const auto& t : all_topics()) all.push_back(t.id);
  return all;
}

// The oldest schema version upgrade() can read: every version's layout is known to
// cdr_decode (version 2 changed no layout; version 3 appended fields, read there as empty).
constexpr uint32_t kOldestReadable = 1;

// A sample of an older version read in its own layout and written again in this build's (the
// fields it did not have empty); false when its bytes do not decode.
template <class Msg>
bool rewrite(std::vector<uint8_t>& bytes) {
  Msg m;
  if (!cdr::decode(bytes.data(), bytes.size(), m)) return false;
  m.schema_version = kSchemaVersion;
  bytes = cdr::encode(m);
  return true;
}

bool rewrite_as(TopicId id, std::vector<uint8_t>& b) {
  switch (id) {
    case TopicId::TrajectoryGroup:
      return rewrite<TrajectoryGroup>(b);
    case TopicId::HindsightGroup:
      return rewrite<HindsightGroup>(b);
    case TopicId::PolicyWeights:
      return rewrite<PolicyWeights>(b);
    case TopicId::Status:
      return rewrite<Status>(b);
    case TopicId::WorkOrder:
      return rewrite<WorkOrder>(b);
  }
  return false;
}

}  // namespace

UpgradeResult upgrade(const std::string& in, const std::string& out) {
  if (std::filesystem::exists(out) && std::filesystem::equivalent(in, out))
    throw Error("upgrade: " + out + " is the input itself; write the upgraded copy elsewhere");
  mcap::Reader reader(in);
  UpgradeResult r;
  try {
    mcap::Writer w(out);
    std::map<uint16_t, uint16_t> channels;  // input channel -> output channel
    mcap::Message m;
    while (reader.next(m)) {
      const auto& ch = reader.channels().at(m.channel_id);
      const auto id = topic_from_name(ch.topic);
      auto& c = channels[m.channel_id];
      if (c == 0) {
        auto meta = ch.metadata;
        if (id) meta["schema_version"] = std::to_string(kSchemaVersion);
        // Schema id 0 is MCAP's "no schema" (a recorder that stores none); an lfh topic gets this
        // build's IDL, any other channel stays without one.
        const auto s = reader.schemas().find(ch.schema_id);
        uint16_t schema = 0;
        if (id)
          schema = w.add_schema(topic_info(*id).type_name, "omgidl", kIdlText);
        else if (s != reader.schemas().end())
          schema = w.add_schema(s->second.name, s->second.encoding, s->second.data);
        c = 1 + w.add_channel(schema, ch.topic, ch.message_encoding, meta);
      }
      const uint32_t v = id ? cdr::schema_version(m.data.data(), m.data.size()) : kSchemaVersion;
      const std::string where = in + ": message " + std::to_string(m.sequence) + " on " + ch.topic;
      if (v > kSchemaVersion || (id && v < kOldestReadable))
        throw Error(where + " is of schema version " + std::to_string(v) + ", which this build cannot upgrade to " +
                    std::to_string(kSchemaVersion) + " (its layout differs)");
      if (v < kSchemaVersion) {
        if (!rewrite_as(*id, m.data))
          throw Error(where + " does not decode as a sample of schema version " + std::to_string(v));
        ++r.upgraded;
      } else {
        ++r.unchanged;
      }
      w.write(c - 1, m.log_time, m.publish_time, m.data.data(), m.data.size());
    }
    w.close();
  } catch (...) {
    std::filesystem::remove(out);
    throw;
  }
  r.problem = reader.problem();
  return r;
}

uint16_t add_topic_channel(mcap::Writer& w, TopicId id, const std::string& partition) {
  const TopicInfo& info = topic_info(id);
  const uint16_t schema = w.add_schema(info.type_name, "omgidl", kIdlText);
  auto meta = qos::describe(id);
  meta["partition"] = partition;
  meta["schema_version"] = std::to_string(kSchemaVersion);
  return w.add_channel(schema, info.name, "cdr", meta);
}

RecordStats record(Participant& p, const RecordOptions& o, Heartbeat* heartbeat,
                   const std::function<void(const RecordStats&)>& progress) {
  mcap::WriterOptions wo;
  wo.zstd = o.zstd;
  wo.profile = "";
  mcap::Writer file(o.path, wo);

  std::vector<std::unique_ptr<RawReader>> readers;
  std::vector<uint16_t> channels;
  Entity waitset(dds_check(dds_create_waitset(p.handle()), "dds_create_waitset"));
  for (TopicId id : or_all(o.topics)) {
    readers.push_back(std::make_unique<RawReader>(p, id, qos::recorder_reader(id)));
    channels.push_back(add_topic_channel(file, id, p.partition()));
    dds_check(dds_waitset_attach(waitset.get(), readers.back()->condition(), 0), "dds_waitset_attach");
  }

  RecordStats stats;
  const auto start = std::chrono::steady_clock::now();
  auto last_flush = start, last_progress = start;
  if (heartbeat) heartbeat->set_state(ProcessState::Running);
  auto limit_reached = [&] {
    if (o.max_messages && stats.messages >= o.max_messages) return true;
    return o.duration_s > 0 && std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(o.duration_s);
  };
  while (!shutdown::requested() && !limit_reached()) {
    dds_check(dds_waitset_wait(waitset.get(), nullptr, 0, DDS_MSECS(100)), "dds_waitset_wait");
    for (size_t i = 0; i < readers.size(); ++i) {
      for (const RawSample& s : readers[i]->take(std::chrono::milliseconds(0), 32)) {
        file.write(channels[i], static_cast<uint64_t>(s.receive_time_ns), static_cast<uint64_t>(s.source_time_ns),
                   s.cdr.data(), s.cdr.size());
        ++stats.messages;
        stats.bytes += s.cdr.size();
        ++stats.per_topic[readers[i]->topic()];
      }
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_flush >= o.flush_every) {
      file.flush();
      last_flush = now;
    }
    if (now - last_progress >= std::chrono::seconds(1)) {
      last_progress = now;
      for (const auto& r : readers) report_incompatible_qos(r->handle(), topic_info(r->topic()).name);
      if (heartbeat) {
        heartbeat->set_counter("messages", static_cast<double>(stats.messages));
        heartbeat->set_counter("bytes", static_cast<double>(stats.bytes));
      }
      if (progress) progress(stats);
    }
  }
  if (heartbeat) heartbeat->set_state(ProcessState::Stopping);
  file.close();
  return stats;
}

ReplayResult replay(Participant& p, const ReplayOptions& o, Heartbeat* heartbeat,
                    const std::function<void(const ReplayResult&)>& progress) {
  mcap::Reader file(o.path);  // throws on a file that is not MCAP at all
  ReplayResult result;
  std::map<uint16_t, std::unique_ptr<RawWriter>> writers;  // by channel id
  std::vector<TopicId> wanted = or_all(o.topics);

  // A channel's writer is made at its first message (the file is read as a stream), and that
  // is where the replay waits for the channel's readers.
  auto writer_for = [&](uint16_t channel_id) -> RawWriter* {
    auto it = writers.find(channel_id);
    if (it != writers.end()) return it->second.get();
    const mcap::Channel& ch = file.channels().at(channel_id);
    const auto id = topic_from_name(ch.topic);
    RawWriter* w = nullptr;
    if (!id) {
      spdlog::warn("replay: skipping channel '{}': not an lfh topic", ch.topic);
    } else if (std::find(wanted.begin(), wanted.end(), *id) != wanted.end()) {
      const auto schema = file.schemas().find(ch.schema_id);
      if (schema == file.schemas().end())
        spdlog::warn(
            "replay: the recording holds no schema for {} (schema id {}); its samples go out as they are, and "
            "readers refuse any of another schema version",
            ch.topic, ch.schema_id);
      else if (schema->second.data != kIdlText)
        spdlog::warn(
            "replay: the recording's IDL for {} differs from this build's; samples of another schema "
            "version will be refused by readers",
            ch.topic);
      auto raw = std::make_unique<RawWriter>(p, *id, qos::writer_for(*id));
      if (o.wait_readers > 0 && !wait_for_matches(raw->handle(), o.wait_readers, o.wait_timeout))
        throw Error("replay: " + std::to_string(o.wait_readers) + " reader(s) of " + ch.topic + " in experiment '" +
                    p.partition() + "' did not appear within " + std::to_string(o.wait_timeout.count()) +
                    " ms (--wait-readers 0 publishes without waiting)");
      w = raw.get();
      writers[channel_id] = std::move(raw);
      return w;
    }
    writers[channel_id] = nullptr;
    return nullptr;
  };

  if (heartbeat) heartbeat->set_state(ProcessState::Running);
  mcap::Message m;
  bool first = true;
  uint64_t first_log_time = 0;
  auto wall_start = std::chrono::steady_clock::now();
  auto last_progress = wall_start;
  while (!shutdown::requested() && file.next(m)) {
    RawWriter* w = writer_for(m.channel_id);
    if (!w) {
      ++result.skipped;
      continue;
    }
    if (first) {
      first = false;
      first_log_time = m.log_time;
      wall_start = std::chrono::steady_clock::now();
    } else if (o.rate > 0) {
      const auto due =
          wall_start +
          std::chrono::nanoseconds(static_cast<int64_t>(static_cast<double>(m.log_time - first_log_time) / o.rate));
      while (!shutdown::requested() && std::chrono::steady_clock::now() < due)
        std::this_thread::sleep_until(std::min(due, std::chrono::steady_clock::now() + std::chrono::milliseconds(50)));
    }
    try {
      w->write(m.data.data(), m.data.size(), static_cast<int64_t>(m.publish_time));
      ++result.messages;
    } catch (const Error& e) {
      ++result.skipped;
      spdlog::error("replay: message {} on {}: {}", m.sequence, file.channels().at(m.channel_id).topic, e.what());
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_progress >= std::chrono::seconds(1)) {
      last_progress = now;
      if (heartbeat) heartbeat->set_counter("messages", static_cast<double>(result.messages));
      if (progress) progress(result);
    }
  }
  result.problem = file.problem();
  if (heartbeat) heartbeat->set_state(ProcessState::Stopping);
  // Reliable delivery: keep the writers until every matched reader has acknowledged.
  for (auto& [id, w] : writers)
    if (w) {
      const dds_return_t rc = dds_wait_for_acks(w->handle(), DDS_SECS(30));
      if (rc != DDS_RETCODE_OK)
        spdlog::warn("replay: {}: not every reader acknowledged within 30 s ({})", topic_info(w->topic()).name,
                     dds_strretcode(rc));
    }
  return result;
}

}  // namespace lfh::recording
