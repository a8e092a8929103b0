#include "mcpl/runtime/clock.hpp"

#include <chrono>
#include <thread>

namespace mcpl {

namespace {
double calibrate() noexcept {
#if MCPL_HAVE_TSC
  using clk = std::chrono::steady_clock;
  const auto t0 = clk::now();
  const Ticks c0 = now_ticks();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto t1 = clk::now();
  const Ticks c1 = now_ticks();
  const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count();
  return c1 > c0 ? ns / static_cast<double>(c1 - c0) : 1.0;
#else
  return 1.0;  // steady_clock ticks are nanoseconds on Linux
#endif
}
}  // namespace

double ns_per_tick() noexcept {
  static const double rate = calibrate();
  return rate;
}

}  // namespace mcpl
