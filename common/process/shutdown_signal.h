// SIGINT/SIGTERM/SIGHUP handling for the services: the signals are blocked in every thread and one thread
// waits for them, so a handler may call anything (e.g. trigger a DDS GuardCondition) safely.
#pragma once
#include <functional>

namespace cs {

// Call first in main(), before any thread (DDS included) is created: threads inherit the blocked mask.
void block_shutdown_signals();

// Starts the waiting thread; on_signal runs in it with the signal number (once per signal received).
void start_shutdown_watch(std::function<void(int)> on_signal);

bool shutdown_requested();
int shutdown_signal_number();

}  // namespace cs
