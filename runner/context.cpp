#include "runner/context.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <thread>

#include "common/error.hpp"
#include "common/shutdown.hpp"
#include "runner/console.hpp"

namespace lfh::runner {

std::vector<std::string> Context::env() const {
  return {"LFH_TORCH_THREADS=" + std::to_string(torch_threads), "OMP_NUM_THREADS=1", "LP_NUM_THREADS=1"};
}

std::string build_id(const std::string& bin) {
  uint64_t h = 1469598103934665603ull;
  std::vector<char> buf(1 << 20);
  for (const char* name : {"lfh-learner", "lfh-actor", "lfh-relabeler", "lfh-eval"}) {
    const std::string path = bin + "/" + name;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("runner: cannot read " + path + " for the build id: " + std::strerror(errno));
    while (in.read(buf.data(), static_cast<std::streamsize>(buf.size())) || in.gcount() > 0) {
      for (std::streamsize i = 0; i < in.gcount(); ++i) {
        h ^= static_cast<unsigned char>(buf[static_cast<size_t>(i)]);
        h *= 1099511628211ull;
      }
      if (in.eof()) break;
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

FileLock::FileLock(const std::string& path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error("runner: cannot open the lock " + path + ": " + std::strerror(errno));
  if (flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  say("waiting for another runner working on " + std::filesystem::path(path).parent_path().string());
  while (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK && errno != EINTR) {
      const int err = errno;
      ::close(fd_);
      throw Error("runner: cannot lock " + path + ": " + std::strerror(err));
    }
    if (shutdown::requested()) {
      ::close(fd_);
      throw Interrupted{};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace lfh::runner
