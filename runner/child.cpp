#include "runner/child.hpp"

#include <fcntl.h>
#include <signal.h>
#include <fmt/format.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <deque>
#include <fstream>
#include <thread>

#include "common/error.hpp"
#include "runner/console.hpp"

extern char** environ;

namespace lfh::runner {
namespace {

int code_of(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

}  // namespace

Child::Child(std::string name, std::vector<std::string> argv, std::string log, std::vector<std::string> env,
             std::string out)
    : name_(std::move(name)),
      argv_(std::move(argv)),
      env_(std::move(env)),
      log_(std::move(log)),
      out_(std::move(out)) {}

Child::~Child() {
  if (pid_ > 0 && running()) stop(std::chrono::seconds(10));
}

void Child::start() {
  // Everything the child needs is built before fork: after it, only async-signal-safe calls.
  std::vector<char*> argv;
  for (auto& a : argv_) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_text;
  for (char** e = environ; *e; ++e) {
    const std::string entry(*e);
    const std::string key = entry.substr(0, entry.find('='));
    bool replaced = false;
    for (const auto& o : env_) replaced |= o.substr(0, o.find('=')) == key;
    if (!replaced) env_text.push_back(entry);
  }
  env_text.insert(env_text.end(), env_.begin(), env_.end());
  std::vector<char*> envp;
  for (auto& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);
  const int log_fd = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log_fd < 0) throw Error("runner: cannot open the log " + log_ + " of " + name_ + ": " + std::strerror(errno));
  const int out_fd = out_.empty() ? log_fd : ::open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out_fd < 0) {
    ::close(log_fd);
    throw Error("runner: cannot open " + out_ + " for the output of " + name_ + ": " + std::strerror(errno));
  }
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    const int err = errno;
    ::close(log_fd);
    if (out_fd != log_fd) ::close(out_fd);
    if (null_fd >= 0) ::close(null_fd);
    throw Error("runner: cannot start " + name_ + ": fork: " + std::strerror(err));
  }
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the runner died before the line above
    if (null_fd >= 0) dup2(null_fd, 0);
    dup2(out_fd, 1);
    dup2(log_fd, 2);
    // The runner's signal dispositions are not the child's: default handlers, nothing blocked.
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    execve(argv[0], argv.data(), envp.data());
    const char* msg = "runner: exec failed: ";
    (void)!write(2, msg, std::strlen(msg));
    (void)!write(2, argv[0], std::strlen(argv[0]));
    (void)!write(2, "\n", 1);
    _exit(127);
  }
  ::close(log_fd);
  if (out_fd != log_fd) ::close(out_fd);
  if (null_fd >= 0) ::close(null_fd);
  setpgid(pid, pid);  // (also in the child: whichever runs first)
  pid_ = pid;
  code_.reset();
  started_ = std::chrono::steady_clock::now();
}

bool Child::running() {
  if (pid_ <= 0 || code_) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    code_ = code_of(status);
    return false;
  }
  return r == 0;
}

std::optional<int> Child::exit_code() {
  running();
  return code_;
}

std::optional<int> Child::wait(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return code_;
}

void Child::signal(int sig) {
  if (pid_ > 0 && !code_) ::kill(pid_, sig);
}

int Child::stop(std::chrono::milliseconds grace) {
  if (!running()) return code_.value_or(0);
  ::kill(pid_, SIGINT);
  ::kill(pid_, SIGCONT);
  if (const auto c = wait(grace)) return *c;
  say_warning(
      fmt::format("{} (pid {}) did not stop within {:.0f} s of SIGINT; killed", name_, pid_, grace.count() / 1000.0));
  ::kill(pid_, SIGKILL);
  return wait(std::chrono::seconds(10)).value_or(137);
}

std::string tail_lines(const std::string& path, int n) {
  std::ifstream in(path);
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(line);
    if (static_cast<int>(last.size()) > n) last.pop_front();
  }
  std::string out;
  for (const auto& l : last) out += "  " + l + "\n";
  return out;
}

}  // namespace lfh::runner
