#include "common/error.hpp"

#include <dds/dds.h>

namespace lfh {

DdsError::DdsError(const std::string& call, int rc)
    : Error(call + ": " + dds_strretcode(rc) + " (" + std::to_string(rc) + ")"), rc_(rc) {}

int dds_check(int rc, const std::string& call) {
  if (rc < 0) throw DdsError(call, rc);
  return rc;
}

}  // namespace lfh
