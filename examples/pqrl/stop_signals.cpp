#include "examples/pqrl/stop_signals.hpp"

#include <csignal>
#include <stdexcept>

namespace pqrl::cli {

namespace {

// A signal handler may only touch a lock-free atomic or a volatile sig_atomic_t.
volatile std::sig_atomic_t stop_signal = 0;
bool installed = false;
struct sigaction previous_int, previous_term;

extern "C" void note_stop_signal(int signal) {
  if (stop_signal != 0) {
    // The second request: stop now, the way the signal would have without us.
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  stop_signal = signal;
}

}  // namespace

StopSignals::StopSignals() {
  if (installed) throw std::logic_error("stop signals: installed already");
  stop_signal = 0;
  struct sigaction action {};
  action.sa_handler = note_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // a write under way is not cut short by the signal
  sigaction(SIGINT, &action, &previous_int);
  sigaction(SIGTERM, &action, &previous_term);
  installed = true;
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
  installed = false;
}

int StopSignals::received() const noexcept { return stop_signal; }

std::string signal_name(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(signal);
}

}  // namespace pqrl::cli
