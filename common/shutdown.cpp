#include "common/shutdown.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>

namespace lfh::shutdown {
namespace {
// Signal handlers can only reach process-wide state; this flag is the one such state lfh has.
std::atomic<bool> g_requested{false};
void on_signal(int) {
  if (g_requested.exchange(true)) _exit(130);  // second Ctrl-C: the user means it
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

}  // namespace lfh::shutdown
