// Process logging: spdlog with the process role and id in every line.
#pragma once

#include <spdlog/spdlog.h>

#include <string>

namespace lfh::log {

struct Options {
  std::string role;            // "learner", "actor", "record", ...
  std::string id;              // process id within the experiment, e.g. "0"
  std::string level = "info";  // trace, debug, info, warn, error
  std::string file;            // also log here when non-empty (appended)
};

// Installs the process-wide default logger (stderr + optional file). Throws lfh::Error on a bad
// level name or an unwritable file.
void init(const Options& options);

}  // namespace lfh::log
