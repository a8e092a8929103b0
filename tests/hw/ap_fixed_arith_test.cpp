// ap_[u]fixed arithmetic against exact arithmetic: the widened result types of + - * / and the
// bitwise operators, exhaustively on small formats, and wide products.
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
