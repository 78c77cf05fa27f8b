// lfh-replay: publishes a recording back into an experiment.
#include <spdlog/spdlog.h>

#include "common/dds.hpp"
#include "common/error.hpp"
#include "common/heartbeat.hpp"
#include "common/process.hpp"
#include "common/recording.hpp"

namespace {

int body(int argc, char** argv) {
  CLI::App app{"lfh-replay: publish an MCAP recording of lfh topics"};
  lfh::ProcessOptions po;
  lfh::add_process_options(app, po);
  lfh::recording::ReplayOptions ro;
  std::vector<std::string> topics;
  int wait_ms = 10000;
  bool fast = false;
  app.add_option("recording", ro.path, "MCAP file to replay")->required();
  app.add_option("--rate", ro.rate, "speed factor against the recorded time (1 = as recorded)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--fast", fast, "as fast as the readers take it (ignores recorded timing)");
  app.add_option("--topics", topics, "topics to replay (default: all in the file)")->delimiter(',');
  app.add_option("--wait-readers", ro.wait_readers, "readers each topic must have before publishing starts");
  app.add_option("--wait-timeout-ms", wait_ms, "how long to wait for those readers");
  CLI11_PARSE(app, argc, argv);
  if (fast) ro.rate = 0;
  ro.wait_timeout = std::chrono::milliseconds(wait_ms);
  for (const auto& n : topics) {
    const auto id = lfh::topic_from_name(n);
    if (!id) throw lfh::Error("--topics: unknown topic '" + n + "'");
    ro.topics.push_back(*id);
  }

  const lfh::Config config = lfh::start_process("replay", po);
  lfh::Domain domain(config.transport);
  lfh::Participant participant(domain, config.experiment);
  lfh::Heartbeat heartbeat(participant, config.experiment, "replay", po.id);
  spdlog::info("replaying {} into experiment '{}' on domain {} at {}", ro.path, config.experiment, domain.id(),
               ro.rate > 0 ? fmt::format("{}x recorded speed", ro.rate) : std::string("reader speed"));
  const auto result = lfh::recording::replay(participant, ro, &heartbeat, [](const lfh::recording::ReplayResult& r) {
    spdlog::info("replayed {} messages", r.messages);
  });
  if (result.problem) {
    heartbeat.set_error(*result.problem);
    spdlog::error("{}; replayed the {} messages before it ({} skipped)", *result.problem, result.messages,
                  result.skipped);
    return 3;
  }
  spdlog::info("replayed {} messages ({} skipped)", result.messages, result.skipped);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-replay", body, argc, argv); }
