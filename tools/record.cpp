// lfh-record: records any subset of an experiment's topics to an MCAP file.
#include <spdlog/spdlog.h>

#include "common/dds.hpp"
#include "common/error.hpp"
#include "common/heartbeat.hpp"
#include "common/process.hpp"
#include "common/recording.hpp"
#include "common/shutdown.hpp"

namespace {

std::vector<lfh::TopicId> parse_topics(const std::vector<std::string>& names) {
  std::vector<lfh::TopicId> ids;
  for (const auto& n : names) {
    const auto id = lfh::topic_from_name(n);
    if (!id)
      throw lfh::Error("--topics: unknown topic '" + n +
                       "' (known: TrajectoryGroup, HindsightGroup, PolicyWeights, Status, WorkOrder)");
    ids.push_back(*id);
  }
  return ids;
}

int body(int argc, char** argv) {
  CLI::App app{"lfh-record: record topics of an experiment to MCAP (stops on SIGINT/SIGTERM)"};
  lfh::ProcessOptions po;
  lfh::add_process_options(app, po);
  lfh::recording::RecordOptions ro;
  std::vector<std::string> topics;
  app.add_option("-o,--output", ro.path, "MCAP file to write")->required();
  app.add_option("--topics", topics, "topics to record (default: all)")->delimiter(',');
  app.add_flag("--zstd", ro.zstd, "compress chunks with zstd");
  app.add_option("--count", ro.max_messages, "stop after this many messages");
  app.add_option("--duration", ro.duration_s, "stop after this many seconds");
  CLI11_PARSE(app, argc, argv);

  const lfh::Config config = lfh::start_process("record", po);
  ro.topics = parse_topics(topics);
  lfh::Domain domain(config.transport);
  lfh::Participant participant(domain, config.experiment);
  lfh::Heartbeat heartbeat(participant, config.experiment, "record", po.id);
  spdlog::info("recording experiment '{}' on domain {} to {}", config.experiment, domain.id(), ro.path);
  const auto stats = lfh::recording::record(participant, ro, &heartbeat, [](const lfh::recording::RecordStats& s) {
    spdlog::info("recorded {} messages, {:.1f} MB", s.messages, s.bytes / 1e6);
  });
  spdlog::info("closed {}: {} messages, {:.1f} MB", ro.path, stats.messages, stats.bytes / 1e6);
  // A signal before --count: the file is whole up to there, but not what was asked for.
  if (ro.max_messages > 0 && stats.messages < ro.max_messages) {
    spdlog::warn("interrupted after {} of the {} messages asked for (--count)", stats.messages, ro.max_messages);
    return 130;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-record", body, argc, argv); }
