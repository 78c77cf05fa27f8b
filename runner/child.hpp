// One process the runner starts: its command, its log (stdout and stderr appended to one file,
// as every lfh process logs there anyway), its own process group (a Ctrl-C in the terminal
// reaches the runner alone, which stops its processes in order: the learner first), and a
// SIGTERM to it should the runner die without stopping it.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace lfh::runner {

class Child {
 public:
  // `argv[0]` is a path. `env`: NAME=value pairs laid over the runner's environment. `out`:
  // where its stdout goes instead of the log ("" : the log).
  Child(std::string name, std::vector<std::string> argv, std::string log, std::vector<std::string> env = {},
        std::string out = "");
  ~Child();  // a child still running is stopped (SIGKILL after 10 s)
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // Starts (or starts again) the command; throws lfh::Error when it cannot be started.
  void start();
  // True while it runs; reaps it once it has ended.
  bool running();
  // Its exit code once ended (128 + N for signal N); nullopt while it runs.
  std::optional<int> exit_code();
  // Blocks until it ends, at most `timeout`; its exit code, or nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  // SIGINT (with SIGCONT, should it be stopped), then SIGKILL after `grace`; returns its exit code
  // and says when the kill was needed.
  int stop(std::chrono::milliseconds grace);
  void signal(int sig);
  // The command its next start() runs (a learner started again resumes: its flags change).
  void set_argv(std::vector<std::string> argv) { argv_ = std::move(argv); }

  const std::string& name() const { return name_; }
  const std::string& log() const { return log_; }
  pid_t pid() const { return pid_; }
  std::chrono::steady_clock::time_point started() const { return started_; }
  int restarts = 0;  // how often the supervisor started it again

 private:
  std::string name_;
  std::vector<std::string> argv_, env_;
  std::string log_, out_;
  pid_t pid_ = -1;
  std::optional<int> code_;
  std::chrono::steady_clock::time_point started_{};
};

// The last `n` lines of a file (for an error that points at a log).
std::string tail_lines(const std::string& path, int n);

}  // namespace lfh::runner
