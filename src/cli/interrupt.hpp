#pragma once
// SIGINT and SIGTERM as a request to stop: the handler makes the stop request that the long loops poll
// (uavsim/common/stop_request.hpp), so the run ends at its next decision (a plan in progress returns its best
// tour so far); the outputs hold every completed episode and say interrupted, and the process exits with 128 + the signal (130, 143), as a
// process killed by it would. A second signal stops at once (outputs are written atomically, so that
// leaves at most a temporary file, never a half-written output).
//
// A plain TrainingMonitor, so that it composes with other monitors (a progress display). The handler only
// stores the signal number in a sig_atomic_t and sets the stop request; everything else happens in the run.

#include "uavsim/run/training.hpp"

namespace uavsim {

class InterruptMonitor final : public TrainingMonitor {
 public:
  /// Installs the handlers. Construct it after the SimGrid engine: the engine's constructor installs its
  /// own SIGINT handler, which exits at once. The destructor restores the previous handlers.
  InterruptMonitor();
  ~InterruptMonitor() override;
  InterruptMonitor(const InterruptMonitor&) = delete;
  InterruptMonitor& operator=(const InterruptMonitor&) = delete;

  bool stop_requested() const override { return received() != 0; }

  /// The first signal received since the handlers were installed (SIGINT or SIGTERM), 0 if none.
  static int received();
  /// 0 if no signal was received, else 128 + the signal: 130 for SIGINT, 143 for SIGTERM.
  static int exit_status();
};

}  // namespace uavsim
