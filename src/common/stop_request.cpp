#include "uavsim/common/stop_request.hpp"

#include <atomic>

namespace uavsim {

namespace {

std::atomic<bool> g_stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "request_stop() is called from a signal handler");

}  // namespace

void request_stop() noexcept { g_stop_requested.store(true, std::memory_order_relaxed); }

bool stop_requested() noexcept { return g_stop_requested.load(std::memory_order_relaxed); }

void clear_stop_request() noexcept { g_stop_requested.store(false, std::memory_order_relaxed); }

}  // namespace uavsim
