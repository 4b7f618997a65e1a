// Signal handlers that only set a flag (async-signal-safe); see app/interrupt.hpp.
#include "app/interrupt.hpp"

#include <csignal>
#include <initializer_list>

namespace sl {

namespace {
volatile std::sig_atomic_t g_signal = 0;
// The first signal asks the run to stop at its next step; a second one ends the process at once.
extern "C" void on_signal(int sig) {
  if (g_signal != 0) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
  g_signal = sig;
}
}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
}

int interrupted() { return static_cast<int>(g_signal); }

}  // namespace sl
