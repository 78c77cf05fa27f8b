// Whole files: read at once, and written so that a crash leaves the old file or the new one,
// never half of one.
#pragma once

#include <string>

namespace lfh {

// The file's bytes; throws lfh::Error "<who>: cannot read <path>".
std::string read_file(const std::string& path, const std::string& who);
// Written to <path>.tmp, then renamed over <path>; throws lfh::Error "<who>: cannot write ...".
void write_file_atomic(const std::string& path, const std::string& bytes, const std::string& who);

}  // namespace lfh
