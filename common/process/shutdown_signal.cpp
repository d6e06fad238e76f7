// Signal handling by a dedicated sigwait thread (no async-signal-safety limits for the reaction).
#include "process/shutdown_signal.h"

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <thread>

namespace cs {
namespace {
std::atomic<int> g_signal{0};

sigset_t shutdown_set() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}
}  // namespace

void block_shutdown_signals() {
  sigset_t set = shutdown_set();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

void start_shutdown_watch(std::function<void(int)> on_signal) {
  std::thread([cb = std::move(on_signal)]() {
    sigset_t set = shutdown_set();
    for (;;) {
      int sig = 0;
      if (sigwait(&set, &sig) != 0) continue;
      g_signal.store(sig);
      if (cb) cb(sig);
    }
  }).detach();
}

bool shutdown_requested() { return g_signal.load() != 0; }
int shutdown_signal_number() { return g_signal.load(); }

}  // namespace cs
