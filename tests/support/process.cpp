#include "tests/support/process.hpp"

#include <unistd.h>

#include <filesystem>

namespace lfh::test {

std::string bin(const std::string& name) { return std::string(LFH_BIN_DIR) + "/" + name; }

std::string scratch_dir() {
  static const std::string dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("lfh-test-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}

TransportConfig on_domain(uint32_t id) {
  TransportConfig t;
  t.domain_id = id;
  return t;
}

int run(const std::vector<std::string>& argv, std::string* out, std::string* err, std::chrono::milliseconds timeout) {
  Process p(argv);
  const int rc = p.wait(timeout);
  if (out) *out = p.out();
  if (err) *err = p.err();
  return rc;
}

}  // namespace lfh::test
