#pragma once
// Stopping on request (Ctrl-C): a program-wide flag that a signal handler may raise
// (request_stop() is one lock-free atomic store, async-signal-safe), which every graph run checks
// at each channel operation and long loops check between their steps. A run that sees it ends
// with Interrupted, its bodies unwound as after any failure; the files finished before it stay
// (mcpl writes each through a temporary, renamed when complete).
#include <atomic>
#include <stdexcept>

namespace mcpl {

class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

namespace detail {
inline std::atomic<bool> stop_flag{false};
static_assert(std::atomic<bool>::is_always_lock_free, "request_stop() must be async-signal-safe");
}  // namespace detail

inline void request_stop() noexcept { detail::stop_flag.store(true, std::memory_order_relaxed); }
inline bool stop_requested() noexcept { return detail::stop_flag.load(std::memory_order_relaxed); }
// For tests and for a program that goes on after an interrupted step.
inline void clear_stop() noexcept { detail::stop_flag.store(false, std::memory_order_relaxed); }
// Between the steps of a long loop.
inline void throw_if_stopped() {
  if (stop_requested()) throw Interrupted();
}

}  // namespace mcpl
