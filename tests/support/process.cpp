#include "tests/support/process.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

namespace lfh::test {

std::string bin(const std::string& name) { return std::string(LFH_BIN_DIR) + "/" + name; }

namespace {
std::string& scratch_path() {
  static std::string path;
  return path;
}
}  // namespace

std::string scratch_dir() {
  std::string& path = scratch_path();
  if (path.empty()) {
    const auto d = std::filesystem::temp_directory_path() / ("lfh-test-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    path = d.string();
  }
  return path;
}

void end_scratch(bool passed) {
  const std::string& path = scratch_path();
  if (path.empty()) return;
  if (!passed) {
    std::fprintf(stderr, "test files kept in %s\n", path.c_str());
    return;
  }
  std::error_code ec;  // a folder that cannot be removed is not a test failure
  std::filesystem::remove_all(path, ec);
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
