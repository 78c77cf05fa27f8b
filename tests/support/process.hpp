// Test support: run lfh binaries as separate processes, with their output in files.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace lfh::test {

// Path of a binary in build/bin.
std::string bin(const std::string& name);
// A fresh scratch directory for this test process.
std::string scratch_dir();

class Process {
 public:
  // Starts argv[0] with the given arguments; stdout and stderr go to files in scratch_dir().
  explicit Process(std::vector<std::string> argv);
  ~Process();  // SIGKILLs a process still running
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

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

// Runs to completion and returns the exit code (or -1 on timeout).
int run(const std::vector<std::string>& argv, std::string* out = nullptr, std::string* err = nullptr,
        std::chrono::milliseconds timeout = std::chrono::seconds(60));

std::string read_file(const std::string& path);

}  // namespace lfh::test
