// The traits layer: the same calls on float, double and ap_fixed, each with its own maths.
#include <gtest/gtest.h>

#include <cmath>

#include "mcpl/numeric/format_name.hpp"
#include "mcpl/numeric/traits.hpp"

namespace mcpl::numeric_test {
namespace {

// A kernel-like template: the length of a 2-vector's polar form, through the traits only.
template <class T>
T polar_length(const T& x, const T& y) {
  const T angle = numeric::atan2(y, x);
  return x * numeric::cos(angle) + y * numeric::sin(angle);
}

TEST(NumericTraits, OneKernelOnEveryNumberType) {
  EXPECT_NEAR(polar_length(3.0, 4.0), 5.0, 1e-12);
  EXPECT_NEAR(polar_length(3.0f, 4.0f), 5.0f, 1e-5f);
  using P = ap_fixed<16, 4, AP_RND, AP_SAT>;
  EXPECT_NEAR(numeric::to_double(polar_length(P(0.3), P(0.4))), 0.5, 4 * std::ldexp(1.0, -12));
}

TEST(NumericTraits, IntegersAndRounding) {
  using P = ap_fixed<16, 4, AP_RND, AP_SAT>;
  EXPECT_EQ(numeric::to_int(P(-2.75)), -2);
  EXPECT_EQ(numeric::to_int(-2.75), -2);
  EXPECT_EQ(numeric::round_to_int(P(-2.5)), -3);
  EXPECT_EQ(numeric::round_to_int(-2.5), -3);
  EXPECT_EQ(numeric::round_to_int(P(2.5)), 3);
  EXPECT_EQ(numeric::to_double(numeric::floor(P(-1.25))), -2.0);
  EXPECT_EQ(numeric::floor(-1.25), -2.0);
  EXPECT_TRUE(numeric::isfinite(P(3)));
  EXPECT_FALSE(numeric::isfinite(std::nan("")));
  EXPECT_FALSE(numeric::isfinite(INFINITY));
  EXPECT_EQ(numeric::to_double(numeric::tiny<P>()), 4 * std::ldexp(1.0, -12));
  EXPECT_EQ(numeric::to_double(numeric::abs(P(-1.5))), 1.5);
  EXPECT_EQ(numeric::to_double(numeric::clamp(P(5), P(-1), P(2))), 2.0);
}

}  // namespace
}  // namespace mcpl::numeric_test

// Format names as synth.yaml writes them, and what is not one: every refusal says why (fuzzing
// found "--2" for the integer bits making std::stoi throw instead).
namespace mcpl::numeric {
namespace {
TEST(FormatName, ParsesTheFixedPointNamesAndRefusesNonNumbersWithAReason) {
  std::string why;
  const auto f = parse_format_name("ap_fixed<16,4>", why);
  ASSERT_TRUE(f.has_value()) << why;
  EXPECT_EQ(f->width, 16);
  EXPECT_EQ(f->integer, 4);
  const auto neg = parse_format_name("ap_ufixed<12,-2>", why);
  ASSERT_TRUE(neg.has_value()) << why;
  EXPECT_EQ(neg->integer, -2);
  for (const char* bad : {"ap_ufixed<12,--2>", "ap_fixed<1-6,4>", "ap_fixed<-,4>", "ap_fixed<16,4-4>", "ap_fixed<16,>"}) {
    why.clear();
    EXPECT_FALSE(parse_format_name(bad, why).has_value()) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
}
}  // namespace
}  // namespace mcpl::numeric
