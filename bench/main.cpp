#include <spdlog/spdlog.h>

#include "bench/bench.hpp"
#include "common/process.hpp"

namespace {
int body(int argc, char** argv) {
  CLI::App app{"lfh-bench: measured figures with a baseline from the same run"};
  app.require_subcommand(1);
  lfh::bench::add_transport(app);
  lfh::bench::add_actor(app);
  lfh::bench::add_learner(app);
  lfh::bench::add_relabeler(app);
  lfh::bench::add_intake(app);
  lfh::bench::add_pipeline(app);
  lfh::bench::add_transfer(app);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
}  // namespace

int main(int argc, char** argv) { return lfh::run_main("lfh-bench", body, argc, argv); }
