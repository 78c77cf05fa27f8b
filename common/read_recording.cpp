#include "common/read_recording.hpp"

#include <spdlog/spdlog.h>

#include "common/cdr_decode.hpp"
#include "common/error.hpp"
#include "common/mcap.hpp"
#include "common/topics.hpp"

namespace lfh {
namespace {

template <class Msg>
bool take(const mcap::Message& m, const std::string& path, const ReadFilter& f, std::vector<Msg>& out,
          uint64_t& skipped) {
  const uint32_t v = cdr::schema_version(m.data.data(), m.data.size());
  if (v != kSchemaVersion) {
    ++skipped;
    return false;
  }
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
  while (reader.next(m)) {
    const auto& ch = reader.channels().at(m.channel_id);
    const auto id = topic_from_name(ch.topic);
    if (!id) {
      ++r.skipped;
      continue;
    }
    if (*id == TopicId::TrajectoryGroup && f.groups) {
      if (take(m, path, f, r.groups, r.skipped) && f.kind && r.groups.back().kind != *f.kind) {
        r.groups.pop_back();
        ++r.skipped;
      }
    } else if (*id == TopicId::HindsightGroup && f.hindsight) {
      take(m, path, f, r.hindsight, r.skipped);
    } else if (*id == TopicId::PolicyWeights && f.weights) {
      take(m, path, f, r.weights, r.skipped);
    } else {
      ++r.skipped;
    }
  }
  r.problem = reader.problem();
  return r;
}

}  // namespace lfh
