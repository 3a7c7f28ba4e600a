#pragma once
// SIGINT and SIGTERM as a request to stop at the next safe point (a long `pqrl train`
// writes a final checkpoint and exits), for as long as a StopSignals object lives. A
// second signal of either kind ends the process at once, as if no handler were set.
#include <stdexcept>
#include <string>

namespace pqrl::cli {

/// Notes SIGINT and SIGTERM instead of ending the process while it lives; the
/// previous handlers come back when it is destroyed. One at a time per process.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  /// The signal received since construction (SIGINT or SIGTERM), 0 when none.
  int received() const noexcept;
};

/// A command stopped by a signal after saving its state: main() prints the message as
/// the one stderr line and exits with 128 + the signal (130 for SIGINT, 143 for
/// SIGTERM), as a shell reports a process ended by it.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& message)
      : std::runtime_error(message), signal_(signal) {}
  /// The signal that stopped the command.
  int signal() const noexcept { return signal_; }

 private:
  int signal_;
};

/// "SIGINT", "SIGTERM" or "signal N".
std::string signal_name(int signal);

}  // namespace pqrl::cli
