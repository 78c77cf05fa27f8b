// Record topics of an experiment to MCAP, and replay a recording, through the raw-CDR path.
//
// File layout (docs/RECORDING.md): one Schema per topic type (encoding "omgidl", the whole
// lfh.idl as its text, named by the IDL type), one Channel per topic (message encoding "cdr",
// QoS and partition in its metadata), log time = receive time, publish time = the writer's
// source timestamp, both in ns since the epoch.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/heartbeat.hpp"
#include "common/mcap.hpp"
#include "common/topics.hpp"

namespace lfh::recording {

struct RecordOptions {
  std::vector<TopicId> topics;  // empty: all four
  std::string path;
  bool zstd = false;
  uint64_t max_messages = 0;                    // stop after this many (0: no limit)
  double duration_s = 0;                        // stop after this long (0: no limit)
  std::chrono::milliseconds flush_every{1000};  // bound on what a crash can lose
};

struct RecordStats {
  uint64_t messages = 0;
  uint64_t bytes = 0;
  std::map<TopicId, uint64_t> per_topic;
};

// Records until shutdown is requested or a limit in `o` is reached; the file is closed properly
// in every case. `progress` is called about once a second.
RecordStats record(Participant& p, const RecordOptions& o, Heartbeat* heartbeat,
                   const std::function<void(const RecordStats&)>& progress);

struct ReplayOptions {
  std::string path;
  double rate = 1.0;        // 1: recorded speed; 2: twice as fast; 0: as fast as readers take
  size_t wait_readers = 1;  // readers each topic must have before the first sample
  std::chrono::milliseconds wait_timeout{10000};
  std::vector<TopicId> topics;  // empty: every topic in the file
};

struct ReplayResult {
  uint64_t messages = 0;               // published
  uint64_t skipped = 0;                // unknown topics, filtered topics, undecodable samples
  std::optional<std::string> problem;  // the file's problem (truncation, corruption), if any
};

ReplayResult replay(Participant& p, const ReplayOptions& o, Heartbeat* heartbeat,
                    const std::function<void(const ReplayResult&)>& progress);

struct UpgradeResult {
  uint64_t upgraded = 0;               // messages of an older schema version rewritten as this build's
  uint64_t unchanged = 0;              // already this build's version, or not an lfh topic (copied as they are)
  std::optional<std::string> problem;  // the input's problem (truncation, corruption), if any
};

// Copies the recording at `in` to `out` with every lfh message of an older schema version
// rewritten as this build's, where its type's layout has not changed since that version (each
// channel gets this build's schema text). Throws lfh::Error, naming the message, for a version
// whose layout differs, a newer one, or a message that does not decode after the rewrite; `out`
// is then removed.
UpgradeResult upgrade(const std::string& in, const std::string& out);

// Adds the schema and channel of a topic to a writer; returns the channel id.
uint16_t add_topic_channel(mcap::Writer& w, TopicId id, const std::string& partition);

}  // namespace lfh::recording
