#include "common/shutdown.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <thread>

namespace lfh::shutdown {
namespace {
// Signal handlers can only reach process-wide state; this flag is the one such state lfh has.
std::atomic<bool> g_requested{false};
std::atomic<int> g_signal{0};

void on_signal(int sig) {
  if (g_requested.exchange(true)) _exit(130);  // second Ctrl-C: the user means it
  g_signal = sig;
}
}  // namespace

void install_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool requested() { return g_requested.load(); }
void request() { g_requested = true; }
int signal_number() { return g_signal.load(); }

bool wait_for(std::chrono::milliseconds d) {
  const auto deadline = std::chrono::steady_clock::now() + d;
  while (!requested() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::min<std::chrono::milliseconds>(d, std::chrono::milliseconds(20)));
  return requested();
}

}  // namespace lfh::shutdown
