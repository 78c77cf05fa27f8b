// Whole files: read at once, and written so that a crash leaves the old file or the new one,
// never half of one.
#pragma once

#include <string>

namespace lfh {

// The file's bytes; throws lfh::Error "<who>: cannot read <path>".
std::string read_file(const std::string& path, const std::string& who);
// Writes `size` bytes to `path` (created or truncated) and closes it; throws lfh::Error
// "<who>: cannot write <path>: <the system's reason>" (e.g. "No space left on device").
void write_file(const std::string& path, const void* data, size_t size, const std::string& who);
// Written to <path>.tmp, then renamed over <path>; throws lfh::Error like write_file (a failed
// rename too), and <path> keeps its old content.
void write_file_atomic(const std::string& path, const std::string& bytes, const std::string& who);

}  // namespace lfh
