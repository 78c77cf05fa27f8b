// A child process with its stdout and stderr captured in files: used by lfh-bench to run its
// peers and ddsperf, and by the tests to run lfh binaries.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace lfh {

class Subprocess {
 public:
  // Starts argv[0] (a path, or a name looked up in PATH) with the given arguments; stdout and
  // stderr go to files under `log_dir`. `env` entries ("NAME=value") are added to the
  // environment. Throws lfh::Error when the program cannot be started.
  Subprocess(std::vector<std::string> argv, const std::string& log_dir, const std::vector<std::string>& env = {});
  ~Subprocess();  // SIGKILLs a process still running
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;

  // Waits for exit; returns the exit code, 128+signal if killed, or -1 on timeout.
  int wait(std::chrono::milliseconds timeout = std::chrono::seconds(60));
  void signal(int sig);
  bool running();
  std::string out() const;  // what it printed so far
  std::string err() const;
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  bool exited_ = false;
  std::string out_path_, err_path_;
};

// The whole content of a file ("" if it cannot be read).
std::string read_text_file(const std::string& path);

}  // namespace lfh
