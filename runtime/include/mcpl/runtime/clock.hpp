#pragma once
// A cheap monotonic clock for always-on profiling: one TSC read per channel operation.
// Ticks are converted to nanoseconds with a rate calibrated once against steady_clock.
#include <cstdint>

#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#define MCPL_HAVE_TSC 1
#else
#include <chrono>
#define MCPL_HAVE_TSC 0
#endif

namespace mcpl {

using Ticks = std::uint64_t;

inline Ticks now_ticks() noexcept {
#if MCPL_HAVE_TSC
  return __rdtsc();
#else
  return static_cast<Ticks>(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

// Nanoseconds per tick, calibrated on first use (about 20 ms, once per program).
double ns_per_tick() noexcept;

inline double ticks_to_ns(double ticks) noexcept { return ticks * ns_per_tick(); }

}  // namespace mcpl
