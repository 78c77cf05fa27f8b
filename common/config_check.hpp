// What a process of each role refuses at start, checked on its config: the files it reads (the
// suite, a Cyclone XML, its identity's DDS Security files, the relabeler's prompts and cassette,
// the robot page's token file and teleop device) and the relations between settings it needs
// (a training K of 2 or more, a micro batch no larger than its global batch, an OpenAI base URL
// that is one). `lfh-config check` runs it for the roles a host runs; every process runs it for
// its own role at start (start_process), so the check and the processes refuse the same things,
// each with the key and what was wrong.
#pragma once

#include <string>
#include <vector>

#include "common/config.hpp"

namespace lfh {

// Roles: "learner", "actor", "relabeler", "robot" (the lab actor); anything else (a tool) gets
// the transport's checks only. Throws config::ConfigError naming the config, the key and why.
void check_for_role(const Config& c, const std::string& role);
void check_for_roles(const Config& c, const std::vector<std::string>& roles);

// "" when `name_or_path` is a suite (a name in the tasks' suites folder or a YAML path, as
// tasks::suite_path resolves it), else what it is not: "neither a suite of DIR nor a file".
std::string suite_missing(const std::string& name_or_path);

}  // namespace lfh
