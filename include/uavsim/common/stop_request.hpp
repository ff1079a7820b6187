#pragma once
// A request to stop, process-wide: the command's SIGINT and SIGTERM handler makes it (src/cli/interrupt.cpp),
// and every loop that may run long polls it: the episode loops (before each decision), ils (its restarts,
// iterations and local searches), optimal's dynamic programme, the ddqn trainer. A loop that sees it stops
// there: ils and optimal return their best plan so far, and an episode in progress ends at once, cut short
// (EpisodeResult::cut_short): it is not recorded, and its run is marked interrupted.
//
// Lock-free atomics only, so that a signal handler may call request_stop().

#include <atomic>

namespace uavsim {

namespace detail {
/// The request itself (stop_request.cpp), read inline: the episode loops poll it before every decision.
extern std::atomic<bool> stop_requested_flag;
}  // namespace detail

/// Asks every long loop to stop. Async-signal-safe.
void request_stop() noexcept;
/// Whether a stop was requested since the last clear_stop_request().
inline bool stop_requested() noexcept { return detail::stop_requested_flag.load(std::memory_order_relaxed); }
/// Forgets the request (a new run starts).
void clear_stop_request() noexcept;

}  // namespace uavsim
