// Runs the streaming server until SIGINT/SIGTERM: render service, listener, I/O threads.
// No Beast in this header.
#pragma once

#include "net/server_state.hpp"

namespace litstream::net {

// Prints "listening on http://H:P" to stdout once it accepts connections. Returns the
// process exit code: 0 after a clean shutdown, 1 when it cannot start (the reason is logged).
int serve(const ServeConfig& config);

}  // namespace litstream::net
