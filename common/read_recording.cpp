#include "common/read_recording.hpp"

#include <spdlog/spdlog.h>

#include "common/cdr_decode.hpp"
#include "common/error.hpp"
#include "common/mcap.hpp"
#include "common/topics.hpp"

namespace lfh {
namespace {

// Messages of the lfh topics by schema version: another version is refused by name.
struct Versions {
  uint64_t ours = 0, other = 0;
  uint32_t other_version = 0;  // the first other version seen
};

template <class Msg>
bool take(const mcap::Message& m, const std::string& path, const ReadFilter& f, std::vector<Msg>& out,
          uint64_t& skipped, Versions& versions) {
  const uint32_t v = cdr::schema_version(m.data.data(), m.data.size());
  if (v != kSchemaVersion) {
    ++skipped;
    if (versions.other++ == 0) versions.other_version = v;
    return false;
  }
  ++versions.ours;
  Msg msg;
  if (!cdr::decode(m.data.data(), m.data.size(), msg))
    throw Error(path + ": message " + std::to_string(m.sequence) + " on " + topic_info(topic_of<Msg>()).name +
                " does not decode as " + topic_info(topic_of<Msg>()).type_name);
  if (!f.experiment.empty() && msg.experiment != f.experiment) {
    ++skipped;
    return false;
  }
  out.push_back(std::move(msg));
  return true;
}

}  // namespace

Recorded read_recording(const std::string& path, const ReadFilter& f) {
  mcap::Reader reader(path);
  Recorded r;
  mcap::Message m;
  Versions versions;
  while (reader.next(m)) {
    const auto& ch = reader.channels().at(m.channel_id);
    const auto id = topic_from_name(ch.topic);
    if (!id) {
      ++r.skipped;
      continue;
    }
    if (*id == TopicId::TrajectoryGroup && f.groups) {
      if (take(m, path, f, r.groups, r.skipped, versions) && f.kind && r.groups.back().kind != *f.kind) {
        r.groups.pop_back();
        ++r.skipped;
      }
    } else if (*id == TopicId::HindsightGroup && f.hindsight) {
      take(m, path, f, r.hindsight, r.skipped, versions);
    } else if (*id == TopicId::PolicyWeights && f.weights) {
      take(m, path, f, r.weights, r.skipped, versions);
    } else {
      ++r.skipped;
    }
  }
  r.problem = reader.problem();
  const std::string theirs = std::to_string(versions.other_version), mine = std::to_string(kSchemaVersion);
  if (versions.other > 0 && versions.ours == 0)
    throw Error(path + ": recorded with message schema version " + theirs + "; this build reads version " + mine +
                " only (" + std::to_string(versions.other) +
                " messages). Rewrite it for this build with `lfh-upgrade " + path +
                " -o NEW.mcap` (where no layout changed in between), or record it again");
  if (versions.other > 0)
    spdlog::warn("{}: {} messages of schema version {} skipped (this build reads {}); {} read", path, versions.other,
                 theirs, mine, versions.ours);
  return r;
}

}  // namespace lfh
