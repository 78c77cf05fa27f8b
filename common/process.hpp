// What every lfh binary does first: the common command-line options, the experiment config
// they select, logging with role and id, and the shutdown handlers.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "common/config.hpp"

namespace lfh {

struct ProcessOptions {
  std::string config_path;        // --config: the experiment YAML ("" = defaults)
  std::string experiment;         // --experiment: overrides `experiment` from the config
  int domain_id = -1;             // --domain: overrides transport.domain_id
  std::string id = "0";           // --id: this process's id within its role
  std::string log_level;          // --log-level: overrides logging.level
  std::string log_file;           // --log-file: also log here
  std::vector<std::string> sets;  // --set key.path=value, applied on top of the config file
};

void add_process_options(CLI::App& app, ProcessOptions& o);

// A flag that is shorthand for `--set KEY=VALUE` (lfh-actor --suite S is --set actor.suite=S):
// its value goes through the config code like any --set, so a setting has one way in and one
// validation. `app` may be a subcommand of the one given to add_process_options.
CLI::Option* add_config_flag(CLI::App& app, ProcessOptions& o, const std::string& flag, const std::string& key,
                             const std::string& help);

// Loads the config, applies the overrides, starts logging as `role` and installs the
// shutdown handlers. Throws lfh::Error (config errors name file, line and key).
Config start_process(const std::string& role, const ProcessOptions& o);

// Keeps freed large blocks in the heap instead of returning them to the kernel, so that the
// next multi-MiB sample reuses warm pages: without it every TrajectoryGroup or PolicyWeights
// sample costs a page fault per 4 KiB twice over (measured: 5-10x on 16 MiB samples, see
// docs/PERFORMANCE.md). Called by start_process(); idempotent.
void tune_allocator_for_large_samples();

// Runs `body`, turning an escaped exception into one logged line and exit code 1.
int run_main(const std::string& role, int (*body)(int, char**), int argc, char** argv);

}  // namespace lfh
