// One shutdown signal for the whole process: SIGINT/SIGTERM set it, any error path may set it,
// and every loop polls it at its timeouts.
#pragma once

namespace lfh::shutdown {

// Installs SIGINT/SIGTERM handlers (a second signal of either kind exits at once, code 130).
void install_handlers();
bool requested();
void request();

}  // namespace lfh::shutdown
