// lfh::Error and the checks that turn Cyclone return codes into it.
#pragma once

#include <stdexcept>
#include <string>

namespace lfh {

// Every failure a library function reports: the text names what failed and where.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// A DDS call failed: `call` is the API name (and context), `rc` its return code.
class DdsError : public Error {
 public:
  DdsError(const std::string& call, int rc);
  int code() const { return rc_; }

 private:
  int rc_;
};

// Throws DdsError when rc < 0; returns rc otherwise (entity handles are positive).
int dds_check(int rc, const std::string& call);

}  // namespace lfh
