// What the runner tells the person at the terminal: one line per event ("lfh-experiment: …"),
// from every lane, never interleaved mid-line, and the same lines in the experiment's log.
#pragma once

#include <string>

namespace lfh::runner {

// Also appends every line to `path` from now on ("" : the terminal only).
void console_log_to(const std::string& path);
// A line on stdout.
void say(const std::string& line);
// A line on stderr: something went wrong or needs the person.
void say_warning(const std::string& line);

}  // namespace lfh::runner
