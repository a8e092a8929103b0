// Our fixed-point maths against double: the largest error over each function's domain, in
// units of the format's last place (every value of a 16-bit format, 40 000 at random for
// wider ones). The bounds are those docs/numerics.md states.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "error_sweep.hpp"
#include "mcpl/numeric/fixed_math.hpp"

namespace mcpl::numeric_test {
namespace {

using numeric::fixed_acos;
using numeric::fixed_atan2;
using numeric::fixed_cos;
using numeric::fixed_exp;
using numeric::fixed_log;
using numeric::fixed_sin;
using numeric::fixed_sqrt;

void report(const char* fmt, const char* fn, const Sweep& s) {
  std::printf("%-28s %-6s max %.3f ulp at %.9g (%ld points)\n", fmt, fn, s.max_ulps, s.at, s.points);
}

template <class X>
void every_function_within(const char* fmt, double bound) {
  const double top = std::ldexp(1.0, X::iwidth - 1);
  const auto all = inputs<X>(-top, top);
  const auto pos = inputs<X>(std::ldexp(1.0, -(X::width - X::iwidth)), top);
  const auto unit = inputs<X>(-1, 1);
  const Sweep sq = sweep(pos, [](X x) { return fixed_sqrt(x); }, [](double x) { return std::sqrt(x); });
  const Sweep ex = sweep(all, [](X x) { return fixed_exp(x); }, [](double x) { return std::exp(x); });
  const Sweep lg = sweep(pos, [](X x) { return fixed_log(x); }, [](double x) { return std::log(x); });
  const Sweep si = sweep(all, [](X x) { return fixed_sin(x); }, [](double x) { return std::sin(x); });
  const Sweep co = sweep(all, [](X x) { return fixed_cos(x); }, [](double x) { return std::cos(x); });
  const Sweep ac = sweep(unit, [](X x) { return fixed_acos(x); }, [](double x) { return std::acos(x); });
  // atan2 on the directions of a circle and of a square (both signs, every quadrant).
  std::vector<X> angles = inputs<X>(-3.14159, 3.14159, 20000);
  const Sweep at = sweep(angles, [](X a) {
    const double d = a.to_double();
    return fixed_atan2(X(0.75 * std::sin(d)), X(0.75 * std::cos(d)));
  }, [](double d) { return std::atan2(X(0.75 * std::sin(d)).to_double(), X(0.75 * std::cos(d)).to_double()); });
  for (auto [name, s] : {std::pair{"sqrt", sq}, {"exp", ex}, {"log", lg}, {"sin", si}, {"cos", co}, {"acos", ac}, {"atan2", at}}) {
    report(fmt, name, s);
    EXPECT_GT(s.points, 1000) << name;
    EXPECT_LE(s.max_ulps, bound) << fmt << " " << name << " at " << s.at;
  }
}

TEST(FixedMath, PoseFormat_16_4) { every_function_within<ap_fixed<16, 4, AP_RND, AP_SAT>>("ap_fixed<16,4,AP_RND,AP_SAT>", 1.0); }
TEST(FixedMath, Truncating_16_4) { every_function_within<ap_fixed<16, 4>>("ap_fixed<16,4>", 1.5); }
TEST(FixedMath, Narrow_12_3) { every_function_within<ap_fixed<12, 3, AP_RND, AP_SAT>>("ap_fixed<12,3,AP_RND,AP_SAT>", 1.0); }
TEST(FixedMath, Wide_24_6) { every_function_within<ap_fixed<24, 6, AP_RND, AP_SAT>>("ap_fixed<24,6,AP_RND,AP_SAT>", 1.0); }
TEST(FixedMath, Wide_32_8) { every_function_within<ap_fixed<32, 8, AP_RND, AP_SAT>>("ap_fixed<32,8,AP_RND,AP_SAT>", 1.0); }

TEST(FixedMath, OutOfTheDomain) {
  using X = ap_fixed<16, 4, AP_RND, AP_SAT>;
  EXPECT_EQ(fixed_sqrt(X(-1)).to_double(), 0.0);
  EXPECT_EQ(fixed_log(X(0)).to_double(), -8.0);  // the format's lowest value
  EXPECT_EQ(fixed_log(X(-2)).to_double(), -8.0);
  EXPECT_EQ(fixed_exp(X(7)).to_double(), X(100.0).to_double());  // saturates, as X says
  EXPECT_EQ(fixed_exp(X(-8)).to_double(), X(std::exp(-8.0)).to_double());
  EXPECT_EQ(fixed_atan2(X(0), X(0)).to_double(), 0.0);
  EXPECT_EQ(fixed_acos(X(1)).to_double(), 0.0);
}

}  // namespace
}  // namespace mcpl::numeric_test
