// SIGINT/SIGTERM → a flag the robot loop checks each tick (the handler itself does nothing
// else: libkhepera calls are not async-signal-safe). C++14.
#pragma once

namespace coop {
namespace khepera {

/// Installs handlers for SIGINT and SIGTERM that set the stop flag.
void install_stop_handlers();
/// True once SIGINT or SIGTERM arrived (or request_stop() was called).
bool stop_requested();
void request_stop();
/// Clears the flag (tests).
void clear_stop_request();

}  // namespace khepera
}  // namespace coop
