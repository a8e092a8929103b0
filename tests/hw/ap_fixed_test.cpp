// ap_[u]fixed from doubles and decimals against SystemC's sc_fix (every quantisation mode, the
// paper's formats and wider than a word), and to decimal text. The conversions from fixed point
// are in ap_fixed_conversion_test.cpp, the arithmetic in ap_fixed_arith_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "oracle.hpp"

namespace mcpl::hw_test {


const char* name(ap_q_mode q) {
  static const char* n[] = {"AP_RND", "AP_RND_ZERO", "AP_RND_MIN_INF", "AP_RND_INF", "AP_RND_CONV", "AP_TRN", "AP_TRN_ZERO"};
  return n[q];
}
const char* name(ap_o_mode o) {
  static const char* n[] = {"AP_SAT", "AP_SAT_ZERO", "AP_SAT_SYM", "AP_WRAP", "AP_WRAP_SM"};
  return n[o];
}

namespace {

// Doubles of every magnitude, ties of the targets' LSBs, values just off them.
std::vector<double> hard_doubles() {
  std::vector<double> v = {0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 1e-300, -1e-300, 1e300, -1e300,
                           INFINITY, -INFINITY, 3.999999999999, -8.0, 7.99609375, 2.5, -2.5, 3.5, -3.5};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> e(-40, 40);
  for (int i = 0; i < 3000; ++i) v.push_back(std::ldexp(u(rng), e(rng)));
  for (int k = -40; k <= 40; ++k)
    for (int lsb : {-20, -12, -4, 0}) {
      const double t = std::ldexp(k + 0.5, lsb);  // a tie
      v.insert(v.end(), {t, std::nextafter(t, 1e9), std::nextafter(t, -1e9)});
    }
  return v;
}

template <int W, int I, bool S, ap_q_mode Q, ap_o_mode O>
void doubles_match_systemc(const std::vector<double>& xs, int& failures) {
  for (double x : xs) {
    if (failures >= 5) return;
    const ap_fixed_base<W, I, S, Q, O, 0> ours(x);
    const Bits want = std::isinf(x) ? bits_of(ap_fixed_base<W, I, S, Q, O, 0>()) : systemc(x, W, I, S, Q, O, 0);
    if (std::isinf(x)) continue;  // SystemC has no infinity for fixed point; checked below
    if (bits_of(ours) != want) {
      ++failures;
      ADD_FAILURE() << "ap_" << (S ? "" : "u") << "fixed<" << W << "," << I << "," << name(Q) << "," << name(O)
                    << ">(" << x << "): " << to_string(bits_of(ours)) << ", SystemC " << to_string(want);
    }
  }
}

template <int W, int I, bool S>
void doubles_in_every_mode() {
  const std::vector<double> xs = hard_doubles();
  int failures = 0;
  [&]<std::size_t... q>(std::index_sequence<q...>) {
    ((doubles_match_systemc<W, I, S, static_cast<ap_q_mode>(q), AP_SAT>(xs, failures),
      doubles_match_systemc<W, I, S, static_cast<ap_q_mode>(q), AP_WRAP>(xs, failures)),
     ...);
  }(std::make_index_sequence<7>{});
}

}  // namespace

// The paper's formats (16-bit pose, 12-bit depth), a 24-bit one, and wider than a word.
TEST(FixedFromDouble, Pose_16_4) { doubles_in_every_mode<16, 4, true>(); }
TEST(FixedFromDouble, Signed_70_30_TwoWords) { doubles_in_every_mode<70, 30, true>(); }
#ifndef MCPL_HW_FEWER_FORMATS
TEST(FixedFromDouble, Depth_12_2_Unsigned) { doubles_in_every_mode<12, 2, false>(); }
TEST(FixedFromDouble, Signed_24_8) { doubles_in_every_mode<24, 8, true>(); }
TEST(FixedFromDouble, Unsigned_100_20_TwoWords) { doubles_in_every_mode<100, 20, false>(); }
#endif

TEST(FixedFromDouble, InfinitySaturatesOrWrapsAndNanIsZero) {
  EXPECT_EQ((ap_fixed<8, 4, AP_TRN, AP_SAT>(INFINITY).to_double()), 7.9375);
  EXPECT_EQ((ap_fixed<8, 4, AP_TRN, AP_SAT>(-INFINITY).to_double()), -8.0);
  EXPECT_EQ((ap_ufixed<8, 4, AP_TRN, AP_SAT>(-INFINITY).to_double()), 0.0);
  EXPECT_EQ((ap_fixed<8, 4, AP_TRN, AP_SAT_ZERO>(INFINITY).to_double()), 0.0);
  EXPECT_EQ((ap_fixed<8, 4>(NAN).to_double()), 0.0);
}

TEST(FixedFromString, DecimalsAreRoundedOnceExactly) {
  const char* decimals[] = {"0.1", "-0.1", "3.999999", "-7.5", "0.0009765625", "1e-3", "12.5e-1",
                            "0.30000000000000000000000000001", "-0.29999999999999999999999999999",
                            "1.03125", "-1.03125", "1.09375", "2.718281828459045235360287"};
  int failures = 0;
  auto check = [&]<ap_q_mode Q>(const char* s) {
    const ap_fixed<16, 4, Q, AP_SAT> ours(s);
    const Bits want = systemc(s, 16, 4, true, Q, AP_SAT, 0);
    if (bits_of(ours) != want && failures++ < 5)
      ADD_FAILURE() << s << " in " << name(Q) << ": " << to_string(bits_of(ours)) << ", SystemC " << to_string(want);
  };
  for (const char* s : decimals) {
    check.operator()<AP_TRN>(s);
    check.operator()<AP_RND>(s);
    check.operator()<AP_RND_CONV>(s);
    check.operator()<AP_RND_ZERO>(s);
    check.operator()<AP_TRN_ZERO>(s);
  }
  EXPECT_EQ((ap_fixed<8, 8>("0x7f").to_int()), 127);
  EXPECT_EQ((ap_fixed<8, 8>("-0b101").to_int()), -5);
}

TEST(FixedToString, DecimalIsExact) {
  EXPECT_EQ((ap_fixed<8, 4>(-1.25).to_string()), "-1.25");
  EXPECT_EQ((ap_ufixed<8, 10>(512).to_string()), "512");
  EXPECT_EQ((ap_fixed<20, 2>(ap_fixed<20, 2>(1) >> 18).to_string()), "0.000003814697265625");  // the LSB
  EXPECT_EQ((ap_fixed<8, -2>(0.1).to_string()), "0.099609375");
  EXPECT_EQ((ap_fixed<11, 6>(22.96875) + ap_ufixed<12, 11>(512.5)).to_string(), "535.46875");
}


}  // namespace mcpl::hw_test
