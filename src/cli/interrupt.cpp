#include "interrupt.hpp"

#include <unistd.h>

#include <csignal>
#include <cstring>

#include "uavsim/common/stop_request.hpp"

namespace uavsim {

namespace {

volatile std::sig_atomic_t g_received = 0;
struct sigaction g_previous_int;
struct sigaction g_previous_term;

// Async-signal-safe only: store, write(2), signal(), raise().
extern "C" void on_signal(int signal) {
  if (g_received == 0) {
    g_received = signal;
    request_stop();  // the long loops (a plan, an episode) poll it
    static const char kMessage[] = "uavsim: stopping (send it again to stop at once)\n";
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    return;
  }
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

}  // namespace

InterruptMonitor::InterruptMonitor() {
  g_received = 0;
  clear_stop_request();
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // system calls in progress (writing the outputs) go on
  sigaction(SIGINT, &action, &g_previous_int);
  sigaction(SIGTERM, &action, &g_previous_term);
}

InterruptMonitor::~InterruptMonitor() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
}

int InterruptMonitor::received() { return g_received; }

int InterruptMonitor::exit_status() { return g_received == 0 ? 0 : 128 + g_received; }

}  // namespace uavsim
