#include "uavsim/common/stop_request.hpp"

namespace uavsim {

std::atomic<bool> detail::stop_requested_flag{false};
static_assert(std::atomic<bool>::is_always_lock_free, "request_stop() is called from a signal handler");

void request_stop() noexcept { detail::stop_requested_flag.store(true, std::memory_order_relaxed); }

void clear_stop_request() noexcept { detail::stop_requested_flag.store(false, std::memory_order_relaxed); }

}  // namespace uavsim
