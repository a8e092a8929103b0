// Sweeps a fixed-point function over its domain and measures its error in units of the
// format's last place, against double evaluated at the same (already quantised) input.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>

namespace mcpl::numeric_test {

struct Sweep {
  double max_ulps = 0;  // the largest error seen
  double at = 0;        // where
  long points = 0;
};

// Every value of a format of at most 16 bits, or `samples` values at random in [lo, hi].
template <class X>
std::vector<X> inputs(double lo, double hi, long samples = 40000) {
  std::vector<X> v;
  constexpr int W = X::width, F = X::width - X::iwidth;
  if constexpr (W <= 16) {
    for (long r = -(1L << (W - 1)); r < (1L << (W - 1)); ++r) {
      const double d = std::ldexp(static_cast<double>(r), -F);
      if (d >= lo && d <= hi) v.push_back(X(d));
    }
  } else {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(lo, hi);
    for (long i = 0; i < samples; ++i) v.push_back(X(u(rng)));
  }
  return v;
}

template <class X, class Fixed, class Reference>
Sweep sweep(const std::vector<X>& xs, Fixed fixed, Reference reference) {
  constexpr int F = X::width - X::iwidth;
  const double ulp = std::ldexp(1.0, -F);
  const double top = std::ldexp(1.0, X::iwidth - 1);
  Sweep s;
  for (const X& x : xs) {
    const double want = reference(x.to_double());
    if (!std::isfinite(want) || std::abs(want) >= top - ulp) continue;  // out of X's range
    const double err = std::abs(fixed(x).to_double() - want) / ulp;
    ++s.points;
    if (err > s.max_ulps) s.max_ulps = err, s.at = x.to_double();
  }
  return s;
}

}  // namespace mcpl::numeric_test
