// lfh-upgrade: a recording made by an older build rewritten for this one, where the message
// layouts allow it (recording::upgrade), so that recorded demonstrations survive a schema bump.
#include <spdlog/spdlog.h>

#include "common/error.hpp"
#include "common/messages.hpp"
#include "common/process.hpp"
#include "common/recording.hpp"

namespace {

int body(int argc, char** argv) {
  CLI::App app{"lfh-upgrade: rewrite an MCAP recording of an older lfh message schema for this build"};
  lfh::ProcessOptions po;
  lfh::add_process_options(app, po);
  std::string in, out;
  app.add_option("recording", in, "MCAP file of an older schema version")->required();
  app.add_option("-o,--output", out, "the upgraded copy")->required();
  CLI11_PARSE(app, argc, argv);
  lfh::start_process("upgrade", po);
  const auto r = lfh::recording::upgrade(in, out);
  spdlog::info("{} -> {}: {} messages rewritten as schema version {}, {} copied as they were", in, out, r.upgraded,
               lfh::kSchemaVersion, r.unchanged);
  if (r.problem) {
    spdlog::error("{}; upgraded the messages before it", *r.problem);
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-upgrade", body, argc, argv); }
