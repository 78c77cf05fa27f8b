// One shutdown signal for the whole process: SIGINT/SIGTERM set it, any error path may set it,
// and every loop polls it at its timeouts.
#pragma once

#include <chrono>

namespace lfh::shutdown {

// Installs SIGINT/SIGTERM handlers (a second signal of either kind exits at once, code 130).
void install_handlers();
bool requested();
void request();
// Sleeps up to `d`, waking early when shutdown is requested; returns requested().
bool wait_for(std::chrono::milliseconds d);
// The signal that asked for shutdown (0 if none or request() was called).
int signal_number();

}  // namespace lfh::shutdown
