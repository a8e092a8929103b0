// ap_[u]fixed against SystemC's sc_fix (every quantisation and overflow mode, exhaustively on
// small formats, from fixed-point, double and decimal sources) and against exact arithmetic
// (the widened result types of + - * / and the bitwise operators, exhaustively).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "oracle.hpp"

namespace mcpl::hw_test {

__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;

const char* name(ap_q_mode q) {
  static const char* n[] = {"AP_RND", "AP_RND_ZERO", "AP_RND_MIN_INF", "AP_RND_INF", "AP_RND_CONV", "AP_TRN", "AP_TRN_ZERO"};
  return n[q];
}
const char* name(ap_o_mode o) {
  static const char* n[] = {"AP_SAT", "AP_SAT_ZERO", "AP_SAT_SYM", "AP_WRAP", "AP_WRAP_SM"};
  return n[o];
}

namespace {

// Every value of three source formats: fraction bits 5, -2 (the LSB is 4) and 11.
template <class F>
void for_each_source(F&& f) {
  for (int v = -256; v < 256; ++v) {
    ap_fixed<9, 4> x;
    x.V = ap_detail::words_of<1>(v);
    f(x);
  }
  for (int v = 0; v < 128; ++v) {
    ap_ufixed<7, 9> x;
    x.V = ap_detail::words_of<1>(v);
    f(x);
  }
  for (int v = -512; v < 512; ++v) {
    ap_fixed<10, -1> x;
    x.V = ap_detail::words_of<1>(v);
    f(x);
  }
}

template <int W, int I, bool S, ap_q_mode Q, ap_o_mode O, int N>
void conversions_match_systemc(int& failures) {
  for_each_source([&](const auto& src) {
    if (failures >= 5) return;
    const double x = src.to_double();  // exact: at most 11 significant bits
    const Bits want = systemc(x, W, I, S, Q, O, N);
    const ap_fixed_base<W, I, S, Q, O, N> from_fixed(src), from_double(x);
    if (bits_of(from_fixed) != want || bits_of(from_double) != want) {
      ++failures;
      ADD_FAILURE() << "ap_" << (S ? "" : "u") << "fixed<" << W << "," << I << "," << name(Q) << ","
                    << name(O) << "," << N << ">(" << x << "): from fixed " << to_string(bits_of(from_fixed))
                    << ", from double " << to_string(bits_of(from_double)) << ", SystemC " << to_string(want);
    }
  });
}

template <int W, int I, bool S, ap_q_mode Q>
void every_overflow_mode(int& failures) {
  conversions_match_systemc<W, I, S, Q, AP_SAT, 0>(failures);
  conversions_match_systemc<W, I, S, Q, AP_SAT_ZERO, 0>(failures);
  conversions_match_systemc<W, I, S, Q, AP_SAT_SYM, 0>(failures);
  conversions_match_systemc<W, I, S, Q, AP_WRAP, 0>(failures);
  if constexpr (W >= 2) conversions_match_systemc<W, I, S, Q, AP_WRAP, 1>(failures);
  if constexpr (W >= 3) conversions_match_systemc<W, I, S, Q, AP_WRAP, 2>(failures);
  if constexpr (S) conversions_match_systemc<W, I, S, Q, AP_WRAP_SM, 0>(failures);
  if constexpr (S && W >= 2) conversions_match_systemc<W, I, S, Q, AP_WRAP_SM, 1>(failures);
  if constexpr (S && W >= 3) conversions_match_systemc<W, I, S, Q, AP_WRAP_SM, 2>(failures);
}

template <int W, int I, bool S>
void every_mode() {
  int failures = 0;
  [&]<std::size_t... q>(std::index_sequence<q...>) {
    (every_overflow_mode<W, I, S, static_cast<ap_q_mode>(q)>(failures), ...);
  }(std::make_index_sequence<7>{});
}

}  // namespace

// Target formats around the sources' ranges: narrower, wider, I > W, I < 0, one bit.
// The sanitizer trees build a subset (MCPL_HW_FEWER_FORMATS): every instantiation is a few
// hundred functions, and the conversions are plain integer code that the Release tree tests.
TEST(FixedConversion, Signed_4_2) { every_mode<4, 2, true>(); }
TEST(FixedConversion, Signed_3_5) { every_mode<3, 5, true>(); }
TEST(FixedConversion, Signed_1_1) { every_mode<1, 1, true>(); }
TEST(FixedConversion, Unsigned_4_2) { every_mode<4, 2, false>(); }
#ifndef MCPL_HW_FEWER_FORMATS
TEST(FixedConversion, Signed_5_0) { every_mode<5, 0, true>(); }
TEST(FixedConversion, Signed_6_m2) { every_mode<6, -2, true>(); }
TEST(FixedConversion, Signed_12_6) { every_mode<12, 6, true>(); }
TEST(FixedConversion, Unsigned_5_7) { every_mode<5, 7, false>(); }
TEST(FixedConversion, Unsigned_2_m3) { every_mode<2, -3, false>(); }
#endif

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

// ---- arithmetic

namespace {

template <class T>
constexpr int F() {
  return T::width - T::iwidth;
}
template <class T>
std::int64_t raw(const T& x) {  // V as a signed integer (formats of at most 63 bits)
  return static_cast<std::int64_t>(x.V.w[0]);
}

template <int W1, int I1, bool S1, int W2, int I2, bool S2>
void arithmetic_is_exact() {
  using A = ap_fixed_base<W1, I1, S1>;
  using B = ap_fixed_base<W2, I2, S2>;
  // Vitis's result types, written out here independently of the header.
  constexpr int F1 = W1 - I1, F2 = W2 - I2, Fm = F1 > F2 ? F1 : F2;
  constexpr int ext_i = (I1 + (S2 && !S1)) > (I2 + (S1 && !S2)) ? (I1 + (S2 && !S1)) : (I2 + (S1 && !S2));
  using Plus = decltype(A() + B());
  using Minus = decltype(A() - B());
  using Mult = decltype(A() * B());
  using Div = decltype(A() / B());
  using And = decltype(A() & B());
  static_assert(Plus::iwidth == ext_i + 1 && Plus::width == ext_i + 1 + Fm && Plus::sign_flag == (S1 || S2));
  static_assert(Minus::iwidth == ext_i + 1 && Minus::width == ext_i + 1 + Fm && Minus::sign_flag);
  static_assert(Mult::width == W1 + W2 && Mult::iwidth == I1 + I2 && Mult::sign_flag == (S1 || S2));
  static_assert(Div::width == W1 + (F2 > 0 ? F2 : 0) + S2 && Div::iwidth == I1 + F2 + S2);
  static_assert(And::iwidth == ext_i && And::width == ext_i + Fm);
  int failures = 0;
  auto each = [](int w, bool s, auto&& f) {
    for (int v = s ? -(1 << (w - 1)) : 0; v < (s ? 1 << (w - 1) : 1 << w); ++v) f(v);
  };
  each(W1, S1, [&](int va) {
    each(W2, S2, [&](int vb) {
      if (failures >= 5) return;
      A a;
      B b;
      a.V = ap_detail::words_of<1>(va);
      b.V = ap_detail::words_of<1>(vb);
      const double x = a.to_double(), y = b.to_double();
      bool ok = (a + b).to_double() == x + y && (a - b).to_double() == x - y && (a * b).to_double() == x * y;
      // Bitwise: on both values aligned to Fm fraction bits.
      const std::int64_t ax = std::int64_t{va} << (Fm - F1), bx = std::int64_t{vb} << (Fm - F2);
      ok = ok && raw(a & b) == (ax & bx) && raw(a | b) == (ax | bx) && raw(a ^ b) == (ax ^ bx);
      // Division: (Va << max(F2, 0)) / Vb, truncated toward zero.
      if (vb != 0) ok = ok && raw(a / b) == (std::int64_t{va} << (F2 > 0 ? F2 : 0)) / vb;
      ok = ok && (a < b) == (x < y) && (a == b) == (x == y) && (a >= b) == (x >= y);
      if (!ok && failures++ < 5) ADD_FAILURE() << "a = " << x << ", b = " << y << " (" << W1 << "," << I1 << " and " << W2 << "," << I2 << ")";
    });
  });
}

}  // namespace

TEST(FixedArithmetic, SignedAndSigned) { arithmetic_is_exact<5, 2, true, 4, 5, true>(); }
TEST(FixedArithmetic, SignedAndUnsigned) { arithmetic_is_exact<5, 2, true, 4, 1, false>(); }
TEST(FixedArithmetic, UnsignedAndSigned) { arithmetic_is_exact<4, 1, false, 6, -1, true>(); }
TEST(FixedArithmetic, UnsignedAndUnsigned) { arithmetic_is_exact<4, 6, false, 3, 1, false>(); }

TEST(FixedArithmetic, TheUserGuidesExamples) {
  ap_fixed<76, 63> r;
  const ap_fixed<5, 2> v1 = 1.125;
  const ap_fixed<75, 62> v2 = 6721.35595703125;
  r = v1 + v2;
  EXPECT_EQ(r.to_string(), "6722.48095703125");
  const ap_fixed<18, 6, AP_RND> t1 = 1.5, t2 = -1.5;
  EXPECT_EQ(t1.range().to_uint64(), 0x01800u);
  EXPECT_EQ(t2.range().to_uint64(), 0x3e800u);
}

TEST(FixedArithmetic, AssignmentQuantisesTheExactResult) {
  // The exact product quantised once, as SystemC does it from its exact sc_fxval.
  int failures = 0;
  for (int va = -16; va < 16; ++va)
    for (int vb = -16; vb < 16; ++vb) {
      ap_fixed<5, 2> a;
      ap_fixed<5, 3> b;
      a.V = ap_detail::words_of<1>(va);
      b.V = ap_detail::words_of<1>(vb);
      const sc_dt::sc_fix sa(a.to_double(), 5, 2), sb(b.to_double(), 5, 3);
      const sc_dt::sc_fxval p = sa * sb, s = sa + sb;
      const ap_fixed<5, 2, AP_RND_CONV, AP_SAT> prod = a * b;
      const ap_fixed<4, 2, AP_RND, AP_WRAP> sum = a + b;
      if ((bits_of(prod) != systemc(p, 5, 2, true, AP_RND_CONV, AP_SAT, 0) ||
           bits_of(sum) != systemc(s, 4, 2, true, AP_RND, AP_WRAP, 0)) &&
          failures++ < 5)
        ADD_FAILURE() << a.to_double() << " and " << b.to_double();
    }
}

TEST(FixedArithmetic, MixesWithIntegersAndApInt) {
  const ap_fixed<8, 4> x = 2.5;
  EXPECT_EQ((x * 3).to_double(), 7.5);
  EXPECT_EQ((3 - x).to_double(), 0.5);
  EXPECT_EQ((x + ap_int<4>(-3)).to_double(), -0.5);
  EXPECT_TRUE(x > 2 && x < ap_uint<3>(3) && x == 2.5);
  EXPECT_EQ(x.to_int(), 2);
  EXPECT_EQ((ap_fixed<8, 4>(-2.5).to_int()), -2);  // toward zero, as a C cast
  EXPECT_EQ((ap_int<8>(ap_fixed<8, 4>(-2.5)).to_int()), -2);
  ap_fixed<8, 4, AP_RND, AP_SAT> acc = 0;
  for (int i = 0; i < 20; ++i) acc += ap_fixed<8, 4>(0.5);
  EXPECT_EQ(acc.to_double(), 7.9375);  // saturated
  EXPECT_EQ((ap_fixed<8, 4>(1.5) << 1).to_double(), 3.0);
  EXPECT_EQ((ap_fixed<8, 4>(-1.5) >> 1).to_double(), -0.75);
  EXPECT_EQ((-ap_fixed<4, 4>(-8)).to_double(), 8.0);  // one bit wider: no overflow
}

TEST(FixedArithmetic, WideProductsAreExact) {
  // 40-bit by 40-bit: an 80-bit product, across two words.
  std::mt19937_64 rng(3);
  for (int i = 0; i < 2000; ++i) {
    const std::int64_t va = static_cast<std::int64_t>(rng()) >> 24, vb = static_cast<std::int64_t>(rng()) >> 24;
    ap_fixed<40, 10> a;
    ap_fixed<40, 20> b;
    a.V = ap_detail::words_of<1>(va);
    b.V = ap_detail::words_of<1>(vb);
    const auto p = a * b;
    static_assert(decltype(p)::width == 80 && decltype(p)::iwidth == 30);
    const i128 want = static_cast<i128>(va) * vb;
    const i128 got = static_cast<i128>((static_cast<u128>(p.V.w[1]) << 64) | p.V.w[0]);
    ASSERT_TRUE(got == want) << va << " * " << vb;
  }
}

}  // namespace mcpl::hw_test
